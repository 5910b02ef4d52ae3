# The plugin SDK end to end. A fixture test runs docs/writing-a-plugin.md
# literally (run_tutorial.sh): install this build tree into a fresh prefix,
# write the example plugin project from the page, configure and build it
# against the installed package only, estimate with it through the installed
# estimator, install it beside the built-in plugins. test_sdk then checks what
# that produced. The checks need the fixture, which contactid_test() cannot
# declare, so test_sdk is set up here the same way with FIXTURES_REQUIRED.
set(SDK_WORK_DIR ${CMAKE_CURRENT_BINARY_DIR}/tutorial)
get_filename_component(SDK_CMAKE_BIN_DIR ${CMAKE_COMMAND} DIRECTORY)

add_test(NAME SdkTutorial.StepsRunLiterally
  COMMAND ${CMAKE_COMMAND} -E env
    "PATH=${SDK_CMAKE_BIN_DIR}:$ENV{PATH}" "CXX=${CMAKE_CXX_COMPILER}"
    bash ${CMAKE_CURRENT_SOURCE_DIR}/run_tutorial.sh
    ${PROJECT_SOURCE_DIR}/docs/writing-a-plugin.md ${PROJECT_BINARY_DIR} ${SDK_WORK_DIR})
set_tests_properties(SdkTutorial.StepsRunLiterally PROPERTIES
  FIXTURES_SETUP contactid_sdk_tutorial
  TIMEOUT 120)

add_executable(test_sdk sdk_install_test.cpp)
target_link_libraries(test_sdk PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(test_sdk PRIVATE
  CONTACTID_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CONTACTID_BINARY_DIR="${PROJECT_BINARY_DIR}"
  SDK_PREFIX="${SDK_WORK_DIR}/prefix"
  SDK_PROJECT_DIR="${SDK_WORK_DIR}/session/my_plugin"
  SDK_PLUGIN_API_VERSION_HEADER="${PROJECT_SOURCE_DIR}/core/include/contactid/plugin_api.hpp")
contactid_warnings(test_sdk)
# Everything the install copies must be built before the tests run.
get_property(sdk_plugin_targets GLOBAL PROPERTY CONTACTID_PLUGIN_TARGETS)
add_dependencies(test_sdk contactid_estimate contactid_simulate contactid_cylinder_sim
                 ${sdk_plugin_targets})
gtest_discover_tests(test_sdk DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED contactid_sdk_tutorial)
