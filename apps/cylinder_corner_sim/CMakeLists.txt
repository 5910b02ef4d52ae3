# contactid_cylsim: the generator of the cylinder-on-a-box task as a library
# (the tests use it directly); contactid-cylinder-sim: its command line.
add_library(contactid_cylsim STATIC
  src/contact_poses.cpp
  src/cylinder_sim.cpp
  src/truth_json.cpp)
target_include_directories(contactid_cylsim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# nlohmann_json is public: truth_to_json() returns a json value.
target_link_libraries(contactid_cylsim PUBLIC contactid_core nlohmann_json::nlohmann_json)
contactid_warnings(contactid_cylsim)

add_executable(contactid_cylinder_sim main.cpp)
set_target_properties(contactid_cylinder_sim PROPERTIES
  OUTPUT_NAME contactid-cylinder-sim
  INSTALL_RPATH "$ORIGIN/../lib")
target_link_libraries(contactid_cylinder_sim PRIVATE contactid_cylsim Boost::program_options)
contactid_warnings(contactid_cylinder_sim)
install(TARGETS contactid_cylinder_sim RUNTIME DESTINATION bin)
