# Byte-identical outputs across runs of contactid-estimate (docs/reliability.md).
contactid_test(NAME test_determinism SOURCES determinism_test.cpp)
add_dependencies(test_determinism contactid_estimate)
target_include_directories(test_determinism PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../messy_data)
target_compile_definitions(test_determinism PRIVATE
  CONTACTID_ESTIMATE_EXE="$<TARGET_FILE:contactid_estimate>")
