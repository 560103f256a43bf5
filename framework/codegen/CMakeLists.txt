# Floor 2¾, codegen: the designed controller as self-contained C99 (generate.h), and that C
# compiled and flown in the loop in place of the library controller (sil.h).
file(GLOB SMC_CODEGEN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(smc_codegen STATIC ${SMC_CODEGEN_SOURCES})
add_library(smc::codegen ALIAS smc_codegen)
smc_precompile(smc_codegen)
smc_unity(smc_codegen 8)
target_include_directories(smc_codegen PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(smc_codegen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(smc_codegen PUBLIC smc::core PRIVATE $<BUILD_INTERFACE:smc_warnings>)
set_target_properties(smc_codegen PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(smc_codegen PRIVATE SMC_VERSION="${PROJECT_VERSION}")
