contactid_test(NAME test_sim
  SOURCES
    test_sim_kinematics.cpp
    test_sim_constraints.cpp
    test_sim_timeline.cpp
    test_sim_noise.cpp
    test_sim_config.cpp
    test_sim_cli.cpp
    test_sim_imperfections.cpp
    tilt_test.cpp
    c4_probe_test.cpp
  LIBRARIES contactid_pegsim)
# The CLI tests run the built executable.
add_dependencies(test_sim contactid_simulate)
target_compile_definitions(test_sim PRIVATE
  CONTACTID_SIMULATE_EXE="$<TARGET_FILE:contactid_simulate>")
