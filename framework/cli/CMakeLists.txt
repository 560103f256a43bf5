# Floor 5, cli: the `smc` tool, a table of commands, one file each in commands/.
add_executable(smc main.cc)
target_include_directories(smc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
smc_component_family(smc NAMESPACE cli::command TYPE cli::Command ACCESSOR cli::commands
                     HEADER smc/cli/command.h SUFFIX _command
                     GLOB ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cc)
target_link_libraries(smc PRIVATE smc::paper smc::compose CLI11::CLI11 smc_warnings)
smc_precompile(smc <CLI/CLI.hpp> <nlohmann/json.hpp>)
target_compile_definitions(smc PRIVATE SMC_VERSION="${PROJECT_VERSION}")
