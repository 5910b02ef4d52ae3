contactid_test(NAME test_window
  SOURCES sliding_window_test.cpp small_svd_test.cpp
  LIBRARIES contactid_core contactid_registry contactid_pegsim)
