add_executable(smc main.cc)
target_link_libraries(smc PRIVATE smc::paper smc::compose CLI11::CLI11 smc_warnings)
target_compile_definitions(smc PRIVATE SMC_VERSION="${PROJECT_VERSION}")
