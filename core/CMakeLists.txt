# contactid_plugin_api: the tiny shared library that anchors the plugin
# interfaces (vtables, typeinfo). Plugins link this and nothing else of ours.
add_library(contactid_plugin_api SHARED src/plugin_api.cpp)
add_library(contactid::plugin_api ALIAS contactid_plugin_api)
target_include_directories(contactid_plugin_api PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_definitions(contactid_plugin_api PUBLIC BOOST_DLL_USE_STD_FS)
target_link_libraries(contactid_plugin_api PUBLIC Eigen3::Eigen Boost::boost)
contactid_warnings(contactid_plugin_api)

# contactid_core: closure solver, segmentation, estimation, I/O. Knows no plugin.
file(GLOB_RECURSE CONTACTID_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM CONTACTID_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/plugin_api.cpp)
add_library(contactid_core SHARED ${CONTACTID_CORE_SOURCES})
add_library(contactid::core ALIAS contactid_core)
target_include_directories(contactid_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(contactid_core
  PUBLIC contactid_plugin_api Eigen3::Eigen
  PRIVATE Ceres::ceres yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
contactid_warnings(contactid_core)
# Installed as contactid::plugin_api and contactid::core (cmake/ContactidInstall.cmake).
# Consumers need C++20 for the headers (std::span); the libraries find each
# other beside themselves.
target_compile_features(contactid_plugin_api PUBLIC cxx_std_20)
set_target_properties(contactid_plugin_api PROPERTIES EXPORT_NAME plugin_api INSTALL_RPATH "\$ORIGIN")
set_target_properties(contactid_core PROPERTIES EXPORT_NAME core INSTALL_RPATH "\$ORIGIN")
install(TARGETS contactid_plugin_api contactid_core EXPORT contactidTargets LIBRARY DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)

# contactid_robot: joint-angle input through a URDF (core/robot/CMakeLists.txt).
add_subdirectory(robot)
