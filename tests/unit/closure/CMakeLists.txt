contactid_test(NAME test_closure
  SOURCES exact_recovery_test.cpp simulated_recovery_test.cpp paper_rows_test.cpp
    exact_condition_test.cpp block_system_test.cpp
  LIBRARIES contactid_core contactid_registry contactid_pegsim)
# exact_condition_test.cpp tests the peg-in-hole plugins' header of exact conditions.
target_include_directories(test_closure PRIVATE ${PROJECT_SOURCE_DIR}/plugins/peg_in_hole)
