# The paper's reproduction: the cases of Thukral & Innocenti's three examples and their claims,
# flown through compose. A room of its own beside the aircraft plant, not a framework concern.
add_library(smc_paper STATIC src/reproduce.cc)
add_library(smc::paper ALIAS smc_paper)
target_include_directories(smc_paper PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(smc_paper PUBLIC smc::report PRIVATE smc_warnings)

# Every shipped aircraft example, compiled in for `smc reproduce` (no files needed at run time).
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH SMC_AIRCRAFT_DIR)
file(GLOB SMC_PAPER_EXAMPLES ${SMC_AIRCRAFT_DIR}/examples/*.toml)
list(SORT SMC_PAPER_EXAMPLES)
set(SMC_EXAMPLE_ENTRIES "")
foreach(example ${SMC_PAPER_EXAMPLES})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${example})
  get_filename_component(stem ${example} NAME_WE)
  file(READ ${example} text)
  string(APPEND SMC_EXAMPLE_ENTRIES "    {\"${stem}\", R\"smc(${text})smc\"},\n")
endforeach()
configure_file(paper_examples.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/paper/paper_examples.h
               @ONLY)
