# contactid_registry: finds, checks and loads plugins with Boost.DLL
# (header-only, BOOST_DLL_USE_STD_FS comes from contactid_plugin_api). It links
# no plugin: everything is found at run time.
add_library(contactid_registry SHARED
  src/discovery.cpp
  src/format.cpp
  src/loader.cpp
  src/registry.cpp
  src/search_path.cpp)
add_library(contactid::registry ALIAS contactid_registry)
target_include_directories(contactid_registry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(contactid_registry PUBLIC contactid_core PRIVATE ${CMAKE_DL_LIBS})
contactid_warnings(contactid_registry)
# Installed as contactid::registry (cmake/ContactidInstall.cmake).
set_target_properties(contactid_registry PROPERTIES EXPORT_NAME registry INSTALL_RPATH "\$ORIGIN")
install(TARGETS contactid_registry EXPORT contactidTargets LIBRARY DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
