contactid_test(NAME test_app SOURCES estimate_cli_test.cpp refinement_cli_test.cpp
  LIBRARIES contactid_core nlohmann_json::nlohmann_json)
add_dependencies(test_app contactid_estimate contactid_simulate)
target_compile_definitions(test_app PRIVATE
  CONTACTID_ESTIMATE_EXE="$<TARGET_FILE:contactid_estimate>"
  CONTACTID_SIMULATE_EXE="$<TARGET_FILE:contactid_simulate>")
