contactid_test(NAME test_estimate
  SOURCES labelled_exact_test.cpp labelled_noise_test.cpp labelled_rejection_test.cpp
  LIBRARIES contactid_core contactid_registry contactid_pegsim)
