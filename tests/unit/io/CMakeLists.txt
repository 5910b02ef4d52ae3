contactid_test(NAME test_io
  SOURCES
    test_pose_csv.cpp
    test_pose_tum.cpp
    test_pose_write.cpp
    test_pose_errors.cpp
    test_pose_file.cpp
  LIBRARIES contactid_core)
