find_package(benchmark 1.7 REQUIRED)

# Example 2's controller as `smc codegen` writes it, in double and in float, generated at build
# time by the smc just built and compiled as the C99 it is (-ffp-contract=off as documented).
set(SMC_BM_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(SMC_BM_GENERATED_SOURCES)
foreach(real double float)
  set(dir ${SMC_BM_GENERATED}/bm_${real})
  add_custom_command(
    OUTPUT ${dir}/bm_${real}.c ${dir}/bm_${real}.h
    COMMAND $<TARGET_FILE:smc> codegen --out ${dir} --force --prefix bm_${real} --real ${real}
            --vectors 256 > /dev/null
    DEPENDS smc aircraft_longitudinal
            ${PROJECT_SOURCE_DIR}/plants/aircraft_longitudinal/examples/example2.toml
    COMMENT "smc codegen: example 2 in ${real} for the benchmarks" VERBATIM)
  list(APPEND SMC_BM_GENERATED_SOURCES ${dir}/bm_${real}.c)
endforeach()
add_library(smc_bm_generated STATIC ${SMC_BM_GENERATED_SOURCES})
target_include_directories(smc_bm_generated PUBLIC ${SMC_BM_GENERATED}/bm_double
                                                   ${SMC_BM_GENERATED}/bm_float)
target_compile_options(smc_bm_generated PRIVATE -std=c99 -O2 -ffp-contract=off -Wall -Wextra -Werror)
set_target_properties(smc_bm_generated PROPERTIES UNITY_BUILD OFF)

add_executable(smc_benchmarks bm_cluster.cc bm_codegen.cc bm_design.cc bm_design_stages.cc bm_montecarlo.cc bm_design_random.cc bm_schedule.cc bm_simulate.cc
               bm_study.cc bm_tune.cc)
target_link_libraries(smc_benchmarks PRIVATE smc_bm_generated smc::report smc::study smc::designers smc::plugins benchmark::benchmark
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
