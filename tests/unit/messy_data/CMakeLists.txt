# Messy pose logs through contactid-estimate (docs/reliability.md): the ones
# it must refuse, with file:line and reason, and the ones it must survive.
contactid_test(NAME test_messy_data
  SOURCES rejected_inputs_test.cpp tolerated_inputs_test.cpp
  LIBRARIES contactid_core nlohmann_json::nlohmann_json)
add_dependencies(test_messy_data contactid_estimate contactid_simulate)
target_include_directories(test_messy_data PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_messy_data PRIVATE
  CONTACTID_ESTIMATE_EXE="$<TARGET_FILE:contactid_estimate>"
  CONTACTID_SIMULATE_EXE="$<TARGET_FILE:contactid_simulate>")
