# The second task (examples/cylinder_corner): its generator's geometry, and
# contactid-estimate end to end on the generator's output, with the plugins
# of plugins/cylinder_corner found like any others.
contactid_test(NAME test_second_task
  SOURCES generator_geometry_test.cpp estimate_end_to_end_test.cpp
  LIBRARIES contactid_cylsim nlohmann_json::nlohmann_json)
add_dependencies(test_second_task contactid_cylinder_sim contactid_estimate)
target_compile_definitions(test_second_task PRIVATE
  CONTACTID_CYLINDER_SIM_EXE="$<TARGET_FILE:contactid_cylinder_sim>"
  CONTACTID_ESTIMATE_EXE="$<TARGET_FILE:contactid_estimate>")
