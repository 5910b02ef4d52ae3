# libFuzzer targets for the parsers of untrusted text: pose CSV, pose TUM and
# the task YAML (docs/reliability.md). Clang only.
#
# The fuzzers link the parsers' own sources (core/src/io, core/src/task, the
# error types and pose helpers), compiled once more into a static library
# with coverage instrumentation and ASan + UBSan, rather than contactid_core:
# the solver needs none of it, and building it that way would only cost time.
# Each target runs for CONTACTID_FUZZ_SECONDS as a CTest test labelled "fuzz",
# from its seed corpus in corpus/<target>/ (scripts/test --fuzz).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CONTACTID_BUILD_FUZZERS needs Clang (libFuzzer); "
                      "configure with CXX=clang++ or run scripts/test --fuzz")
endif()
set(CONTACTID_FUZZ_SECONDS 60 CACHE STRING "How long each fuzz test runs, in seconds")
set(CONTACTID_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
                              -fno-omit-frame-pointer)

set(core ${PROJECT_SOURCE_DIR}/core)
file(GLOB parser_sources CONFIGURE_DEPENDS ${core}/src/io/*.cpp ${core}/src/task/*.cpp)
add_library(contactid_fuzz_parsers STATIC ${parser_sources} ${core}/src/errors.cpp
                                          ${core}/src/pose.cpp)
target_include_directories(contactid_fuzz_parsers PUBLIC ${core}/include)
target_link_libraries(contactid_fuzz_parsers PUBLIC Eigen3::Eigen Boost::boost yaml-cpp)
target_compile_definitions(contactid_fuzz_parsers PUBLIC BOOST_DLL_USE_STD_FS)
target_compile_options(contactid_fuzz_parsers PUBLIC ${CONTACTID_FUZZ_SANITIZERS}
                       PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(contactid_fuzz_parsers PUBLIC ${CONTACTID_FUZZ_SANITIZERS})
contactid_warnings(contactid_fuzz_parsers)

add_custom_target(contactid_fuzzers)

# contactid_fuzzer(<name>): fuzz_<name>.cpp, seeds in corpus/<name>/.
function(contactid_fuzzer name)
  set(target fuzz_${name})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE contactid_fuzz_parsers)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  contactid_warnings(${target})
  add_dependencies(contactid_fuzzers ${target})
  # New inputs go to the build tree's corpus (listed first), never the repo's.
  set(found ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${found})
  add_test(NAME ${target}
           COMMAND ${target} -max_total_time=${CONTACTID_FUZZ_SECONDS} -timeout=10
                   -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1
                   ${found} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  # libFuzzer stops itself; the CTest timeout only catches a hang of the harness.
  math(EXPR timeout "${CONTACTID_FUZZ_SECONDS} * 2 + 120")
  set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT ${timeout}
                       ENVIRONMENT "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
endfunction()

contactid_fuzzer(pose_csv)
contactid_fuzzer(pose_tum)
contactid_fuzzer(task_config)
