contactid_test(NAME test_refine
  SOURCES refine_exact_test.cpp refine_noise_test.cpp refine_parts_test.cpp refine_tilt_test.cpp
    tilt_search_test.cpp refine_conditions_test.cpp refine_margin_test.cpp refine_c4_test.cpp
  LIBRARIES contactid_core contactid_registry contactid_pegsim Ceres::ceres
  TIMEOUT 1200)
# refine_parts_test.cpp and refine_margin_test.cpp test the refinement's internal parts.
target_include_directories(test_refine PRIVATE ${PROJECT_SOURCE_DIR}/core/src/refine)
