contactid_test(NAME test_refine
  SOURCES refine_exact_test.cpp refine_noise_test.cpp
  LIBRARIES contactid_core contactid_registry contactid_pegsim Ceres::ceres)
