# The plugin SDK end to end: install, the tutorial of docs/plugins.md, the template out of tree.
# Skipped under sanitizers: the installed static libraries are instrumented, and a downstream
# project built without the sanitizer flags could not link against them.
if(NOT SMC_SANITIZE)
  add_test(NAME Sdk.ReadmeTutorialAndTemplateOutOfTree
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tutorial_test.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(Sdk.ReadmeTutorialAndTemplateOutOfTree PROPERTIES TIMEOUT 900
                       # The longest test (an install and two out-of-tree builds): started first, so
                       # that `ctest -j2` on a clean tree does not end on it alone.
                       COST 1000)
endif()
