contactid_test(NAME test_task
  SOURCES
    test_task_load.cpp
    test_task_syntax.cpp
    test_task_network.cpp
    test_task_settings.cpp
    test_task_plugins.cpp
    test_sample_durations.cpp
    test_task_refinement.cpp
    test_task_stride.cpp
  LIBRARIES contactid_core yaml-cpp)
