contactid_test(NAME test_closure
  SOURCES exact_recovery_test.cpp simulated_recovery_test.cpp paper_rows_test.cpp
  LIBRARIES contactid_core contactid_registry contactid_pegsim)
