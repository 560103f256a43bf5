# Floor 5, cli: the `smc` tool, a table of commands, one file each in commands/.
add_executable(smc main.cc)
target_include_directories(smc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
smc_component_family(smc NAMESPACE cli::command TYPE cli::Command ACCESSOR cli::commands
                     HEADER smc/cli/command.h SUFFIX _command
                     GLOB ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cc)
target_link_libraries(smc PRIVATE smc::paper smc::report CLI11::CLI11 smc_warnings)
# One translation unit for the whole tool: CLI11 is header-only, and every file that includes
# it compiles its App and validators again (about 12 s a file).
set_target_properties(smc PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_compile_definitions(smc PRIVATE SMC_VERSION="${PROJECT_VERSION}")
if(TARGET smc_cluster)
  target_link_libraries(smc PRIVATE smc::cluster)
  target_compile_definitions(smc PRIVATE SMC_HAVE_MPI=1)
endif()
