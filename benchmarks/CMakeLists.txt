find_package(benchmark 1.7 REQUIRED)

add_executable(smc_benchmarks bm_cluster.cc bm_design.cc bm_montecarlo.cc bm_design_random.cc bm_schedule.cc bm_simulate.cc
               bm_study.cc bm_tune.cc)
target_link_libraries(smc_benchmarks PRIVATE smc::report smc::study smc::designers smc::plugins benchmark::benchmark
                      smc_warnings)
target_compile_definitions(smc_benchmarks PRIVATE SMC_PLUGIN_DIR="${SMC_PLUGIN_OUTPUT_DIR}"
                           SMC_PROJECT_DIR="${PROJECT_SOURCE_DIR}" SMC_EXE="$<TARGET_FILE:smc>"
                           SMC_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(smc_benchmarks smc aircraft_longitudinal maglev)
# One precompiled header and one unity batch for the benchmark files, which parse the same
# Eigen, Google Benchmark and smc headers. bm_simulate.cc keeps a unit of its own: its
# hand-written loop is the baseline the simulation ratios are quoted against.
smc_precompile(smc_benchmarks <benchmark/benchmark.h>)
smc_unity(smc_benchmarks 8)
set_source_files_properties(bm_simulate.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
