# contactid_bench: the Google Benchmark suite (issue 5). Built with the normal
# build; scripts/bench runs it and prints the table of figures and ratios.
# Timings belong in benchmarks, never in pass/fail checks; the one ctest test
# below only runs every benchmark once on its real data (the pipeline at its
# smallest size, the scaling benchmarks at their smallest pair), so that a
# benchmark that crashes or throws is caught.
find_package(benchmark REQUIRED)
add_executable(contactid_bench
  bench_window_engine.cpp
  bench_likelihood.cpp
  bench_csv.cpp
  bench_pipeline.cpp
  bench_stream.cpp
  bench_scaling.cpp
  bench_refine.cpp
  bench_ten_minute_log.cpp)
target_link_libraries(contactid_bench PRIVATE
  contactid_core contactid_registry contactid_pegsim benchmark::benchmark_main)
target_include_directories(contactid_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_compile_definitions(contactid_bench PRIVATE
  CONTACTID_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CONTACTID_PLUGIN_DIR="${CONTACTID_PLUGIN_OUTPUT_DIR}"
  CONTACTID_BIN_DIR="$<TARGET_FILE_DIR:contactid_estimate>")
contactid_warnings(contactid_bench)
# The benchmarks load the project's plugins from the build tree.
get_property(plugin_targets GLOBAL PROPERTY CONTACTID_PLUGIN_TARGETS)
if(plugin_targets)
  add_dependencies(contactid_bench ${plugin_targets})
endif()
# BM_EstimateTenMinuteLog runs the apps themselves.
add_dependencies(contactid_bench contactid_estimate contactid_simulate)
add_test(NAME Bench.EveryBenchmarkRunsToTheEnd
  COMMAND contactid_bench
    "--benchmark_filter=BM_Engine|BM_Network|BM_Likelihood|BM_ParsePoseCsv|BM_Pipeline/2/|BM_PipelineThreads/50/|BM_PipelineScaling/1/2/|BM_EstimateScaling/1/2$|BM_StreamLatency|BM_TwoPass/3|BM_Refine/3"
    --benchmark_min_time=0.01)
