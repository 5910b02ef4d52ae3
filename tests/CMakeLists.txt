include(GoogleTest)

# contactid_test(NAME <name> SOURCES <src>... [LIBRARIES <lib>...] [TIMEOUT <seconds>])
# TIMEOUT: each test's own limit, above scripts/test's default of 600 s, for
# suites whose longest tests run whole searches (on a loaded machine they
# have taken 544 s of those 600).
function(contactid_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${ARG_NAME} PRIVATE
    CONTACTID_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CONTACTID_BINARY_DIR="${PROJECT_BINARY_DIR}"
    CONTACTID_PLUGIN_DIR="${CONTACTID_PLUGIN_OUTPUT_DIR}")
  contactid_warnings(${ARG_NAME})
  # Tests load the project's plugins from the build tree: build them first.
  get_property(plugin_targets GLOBAL PROPERTY CONTACTID_PLUGIN_TARGETS)
  if(plugin_targets)
    add_dependencies(${ARG_NAME} ${plugin_targets})
  endif()
  target_include_directories(${ARG_NAME} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  if(ARG_TIMEOUT)
    gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  else()
    gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# Each folder under tests/unit is one module's suite with its own CMakeLists.
file(GLOB CONTACTID_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(dir ${CONTACTID_TEST_DIRS})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(CONTACTID_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# libFuzzer targets (tests/fuzz): Clang only; scripts/test --fuzz builds them.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  option(CONTACTID_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz" ON)
endif()
if(CONTACTID_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
