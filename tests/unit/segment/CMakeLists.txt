contactid_test(NAME test_segment
  SOURCES decoder_test.cpp agreement_test.cpp noise_test.cpp scores_test.cpp automatic_test.cpp
    outliers_test.cpp posterior_test.cpp stride_test.cpp state_rows_test.cpp boundary_test.cpp
    c4_segmentation_test.cpp fixed_prior_test.cpp onset_test.cpp
  LIBRARIES contactid_core contactid_registry contactid_pegsim)
