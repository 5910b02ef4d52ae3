# contactid_pegsim: the kinematically exact peg-in-hole simulator as a library
# (the tests use it directly); contactid-simulate: its command line.
add_library(contactid_pegsim STATIC
  src/config.cpp
  src/peg_kinematics.cpp
  src/contact_phases.cpp
  src/imperfections.cpp
  src/free_motion.cpp
  src/timeline.cpp
  src/simulate.cpp
  src/truth_json.cpp)
target_include_directories(contactid_pegsim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# nlohmann_json is public: truth_to_json() returns a json value.
target_link_libraries(contactid_pegsim PUBLIC contactid_core nlohmann_json::nlohmann_json)
contactid_warnings(contactid_pegsim)

# The joint-log output (--joint-output) lives in the executable, so that the
# pegsim library the tests use needs no robot model.
add_executable(contactid_simulate main.cpp src/joint_log_output.cpp)
set_target_properties(contactid_simulate PROPERTIES OUTPUT_NAME contactid-simulate)
target_link_libraries(contactid_simulate PRIVATE contactid_pegsim contactid_robot
  Boost::program_options)
target_compile_definitions(contactid_simulate PRIVATE
  CONTACTID_VERSION="${PROJECT_VERSION}")
contactid_warnings(contactid_simulate)
# Installed in <prefix>/bin; finds libcontactid_core.so in <prefix>/lib.
set_target_properties(contactid_simulate PROPERTIES INSTALL_RPATH "\$ORIGIN/../lib")
install(TARGETS contactid_simulate RUNTIME DESTINATION bin)
