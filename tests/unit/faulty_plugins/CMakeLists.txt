# Deliberately broken plugins (faulty_c1.cpp, one fault each), built like the
# registry's fixtures (MODULE, no prefix, hidden visibility, plugin_api only),
# each into its own folder of this build directory so that a test sees only
# its own; never installed. They get the build's flags like every plugin, so
# the sanitizer build instruments them too.
set(FAULTY_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
set(faulty_targets "")
foreach(fault throws nan extra_column extra_row missing_symbol wrong_abi)
  string(TOUPPER ${fault} upper)
  set(target faulty_plugin_${fault})
  add_library(${target} MODULE faulty_c1.cpp)
  target_link_libraries(${target} PRIVATE contactid::plugin_api)
  target_compile_definitions(${target} PRIVATE FAULT_${upper} FAULTY_NAME="faulty_${fault}")
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME contactid_plugin_faulty_${fault}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${FAULTY_PLUGIN_DIR}/${fault})
  contactid_warnings(${target})
  list(APPEND faulty_targets ${target})
endforeach()

contactid_test(NAME test_faulty_plugins SOURCES faulty_plugins_test.cpp
  LIBRARIES contactid_registry)
add_dependencies(test_faulty_plugins contactid_estimate ${faulty_targets})
target_include_directories(test_faulty_plugins PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../messy_data)
target_compile_definitions(test_faulty_plugins PRIVATE
  FAULTY_PLUGIN_DIR="${FAULTY_PLUGIN_DIR}"
  CONTACTID_ESTIMATE_EXE="$<TARGET_FILE:contactid_estimate>")
