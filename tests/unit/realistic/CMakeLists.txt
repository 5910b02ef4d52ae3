contactid_test(NAME test_realistic
  SOURCES realistic_segmentation_test.cpp
  LIBRARIES contactid_core contactid_registry contactid_pegsim)
