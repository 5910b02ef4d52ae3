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
  PRIVATE Ceres::ceres yaml-cpp nlohmann_json::nlohmann_json)
contactid_warnings(contactid_core)
install(TARGETS contactid_plugin_api contactid_core LIBRARY DESTINATION lib)
