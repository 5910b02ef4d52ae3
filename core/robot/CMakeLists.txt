# contactid_robot: joint-angle input through a URDF. Forward kinematics, the
# Jacobian and inverse kinematics come from orocos-kdl; urdfdom reads and checks
# the URDF and kdl_parser turns it into a KDL tree (docs/dependencies.md). It
# produces the core's Trajectory, so the rest of the pipeline is unchanged; the
# core itself does not depend on it.
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
# kdl_parser's CMake config is catkin's and pulls in ROS packages; the library
# and its header are all that is needed.
find_library(CONTACTID_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(CONTACTID_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)

add_library(contactid_robot SHARED
  src/urdf_chain.cpp
  src/chain_kinematics.cpp
  src/csv_line.cpp
  src/joint_csv.cpp
  src/joint_limits.cpp
  src/joint_trajectory.cpp
  src/joint_noise.cpp
  src/robot_task.cpp
  src/joint_input.cpp)
add_library(contactid::robot ALIAS contactid_robot)
target_include_directories(contactid_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# KDL, urdfdom and kdl_parser stay private: the public headers use Eigen only.
target_include_directories(contactid_robot SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS}
  ${CONTACTID_KDL_PARSER_INCLUDE_DIR})
target_link_libraries(contactid_robot
  PUBLIC contactid_core Eigen3::Eigen
  PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model ${CONTACTID_KDL_PARSER_LIBRARY}
          console_bridge::console_bridge)
contactid_warnings(contactid_robot)
set_target_properties(contactid_robot PROPERTIES INSTALL_RPATH "\$ORIGIN")
install(TARGETS contactid_robot LIBRARY DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
