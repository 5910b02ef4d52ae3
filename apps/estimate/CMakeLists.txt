# The estimator's pieces other than main() live in a library the tests link.
add_library(contactid_estimate_lib STATIC src/task_binding.cpp src/result_output.cpp
  src/segmentation_output.cpp src/report_launch.cpp src/outlier_report.cpp
  src/stream_mode.cpp src/stream_json.cpp src/tilt_search_output.cpp)
target_include_directories(contactid_estimate_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(contactid_estimate_lib
  PUBLIC contactid_core contactid_registry nlohmann_json::nlohmann_json)
contactid_warnings(contactid_estimate_lib)

add_executable(contactid_estimate src/main.cpp)
set_target_properties(contactid_estimate PROPERTIES OUTPUT_NAME contactid-estimate)
target_link_libraries(contactid_estimate PRIVATE contactid_estimate_lib Boost::program_options
  contactid_robot)
contactid_warnings(contactid_estimate)
# The estimator is useless without the project's plugins beside it.
get_property(plugin_targets GLOBAL PROPERTY CONTACTID_PLUGIN_TARGETS)
add_dependencies(contactid_estimate ${plugin_targets})
# Installed in <prefix>/bin; it finds libcontactid_*.so in <prefix>/lib without
# LD_LIBRARY_PATH and its plugins in <prefix>/lib/contactid/plugins.
set_target_properties(contactid_estimate PROPERTIES INSTALL_RPATH "\$ORIGIN/../lib")
install(TARGETS contactid_estimate RUNTIME DESTINATION bin)
