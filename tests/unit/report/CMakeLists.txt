# The report (apps/report): contactid-estimate --report end to end on a
# simulated insertion, labelled multi-input runs, and the failure paths.
contactid_test(NAME test_report
  SOURCES report_simulated_test.cpp report_modes_test.cpp
  LIBRARIES contactid_core nlohmann_json::nlohmann_json)
add_dependencies(test_report contactid_simulate contactid_estimate)
target_compile_definitions(test_report PRIVATE
  CONTACTID_SIMULATE_EXE="$<TARGET_FILE:contactid_simulate>"
  CONTACTID_ESTIMATE_EXE="$<TARGET_FILE:contactid_estimate>"
  CONTACTID_REPORT_EXE="${PROJECT_BINARY_DIR}/bin/contactid-report")
