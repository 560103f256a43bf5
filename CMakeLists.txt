cmake_minimum_required(VERSION 3.25)
# C: the benchmarks compile the controller `smc codegen` writes (C99) beside the library's.
project(smc VERSION 0.1.0 DESCRIPTION "Sliding-mode controller design, simulation and tuning"
        LANGUAGES CXX C)

include(GNUInstallDirs)

option(SMC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SMC_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
set(SMC_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list, e.g. address,undefined")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# GCC collects its garbage each time its heap has grown by 100% over at least 128 MiB; smc's
# translation units allocate 0.5-2.5 GiB (Eigen's templates), so that is several collections a
# file, 5-10% of the compile time. From 1 GiB on and growth of 400%, at most one (peak memory
# +0.3 GiB for the largest file). The objects are the same, byte for byte.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(--param=ggc-min-heapsize=1048576 --param=ggc-min-expand=400)
endif()

if(SMC_SANITIZE)
  add_compile_options(-fsanitize=${SMC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SMC_SANITIZE})
endif()

# Build tree mirrors the install tree, so `bin/smc` finds `lib/smc/plugins` in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(SMC_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/smc/plugins)
set(SMC_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/smc/plugins)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(NLopt 2.7 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warnings as errors for our own targets only.
add_library(smc_warnings INTERFACE)
target_compile_options(smc_warnings INTERFACE -Wall -Wextra -Werror
  # GCC 12 reports false -Wrestrict, -Wstringop-overflow/-overread and -Warray-bounds inside
  # std::string (GCC bugs 105651, 105329), depending on what is inlined (precompiled headers and
  # the optimization level change that).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict
  -Wno-stringop-overflow -Wno-stringop-overread -Wno-array-bounds>)
if(SMC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # Sanitizer instrumentation makes GCC's flow analysis report false "may be used
  # uninitialized" on std::variant and Eigen storage; the sanitizers check that for real.
  target_compile_options(smc_warnings INTERFACE -Wno-maybe-uninitialized)
endif()

include(cmake/SmcPlugin.cmake)
include(cmake/SmcComponents.cmake)
include(cmake/SmcPch.cmake)

# The floors, bottom up: each may use only those below it.
add_subdirectory(framework/base)
add_subdirectory(framework/cluster)
add_subdirectory(framework/linalg)
add_subdirectory(framework/core)
add_subdirectory(designers)
add_subdirectory(framework/estimation)
add_subdirectory(framework/codegen)
add_subdirectory(plugins)
add_subdirectory(framework/study)
add_subdirectory(framework/output)
add_subdirectory(framework/compose)
add_subdirectory(framework/report)
add_subdirectory(plants/aircraft_longitudinal/paper)
add_subdirectory(framework/cli)
add_subdirectory(framework/python)
add_subdirectory(plants)

if(SMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SMC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# Install: headers, libraries, the smc tool, the shipped plugins and the CMake package.
include(CMakePackageConfigHelpers)
set(SMC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/smc)
foreach(target base plant plugin_api plugins linalg core designers study output compose report)
  set_target_properties(smc_${target} PROPERTIES EXPORT_NAME ${target})
endforeach()
set_target_properties(smc PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# What a plant plugin needs (smcTargets), and the study and configuration floors on request
# (find_package(smc COMPONENTS study compose): smcStudyTargets), so that a plugin author pays
# for neither toml++ nor nlohmann-json.
install(TARGETS smc_base smc_plant smc_plugin_api smc_plugins smc_linalg smc_core smc_designers
        EXPORT smcTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS smc_estimation smc_codegen smc_study smc_output smc_compose smc_report
        EXPORT smcStudyTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS smc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY framework/base/include/ framework/linalg/include/ framework/core/include/
                  framework/estimation/include/ framework/codegen/include/ framework/study/include/
                  framework/output/include/ framework/compose/include/
                  framework/report/include/ designers/include/
                  plugins/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT smcTargets NAMESPACE smc:: DESTINATION ${SMC_CMAKE_DIR})
install(EXPORT smcStudyTargets NAMESPACE smc:: DESTINATION ${SMC_CMAKE_DIR})
configure_package_config_file(cmake/smcConfig.cmake.in ${PROJECT_BINARY_DIR}/smcConfig.cmake
                              INSTALL_DESTINATION ${SMC_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/smcConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/smcConfig.cmake ${PROJECT_BINARY_DIR}/smcConfigVersion.cmake
              cmake/SmcPlugin.cmake
        DESTINATION ${SMC_CMAKE_DIR})
