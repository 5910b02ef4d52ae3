contactid_test(NAME test_robot
  SOURCES fk_test.cpp urdf_validation_test.cpp joint_log_test.cpp robot_task_test.cpp
    noise_propagation_test.cpp
  LIBRARIES contactid_robot contactid_core)

# End to end through the two apps, as a user runs them.
contactid_test(NAME test_robot_cli SOURCES robot_cli_test.cpp end_to_end_test.cpp
  LIBRARIES contactid_core nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(test_robot_cli contactid_estimate contactid_simulate)
target_compile_definitions(test_robot_cli PRIVATE
  CONTACTID_ESTIMATE_EXE="$<TARGET_FILE:contactid_estimate>"
  CONTACTID_SIMULATE_EXE="$<TARGET_FILE:contactid_simulate>")
