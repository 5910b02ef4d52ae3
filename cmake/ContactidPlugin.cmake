# contactid_add_plugin(NAME <name> SOURCES <src>... [LIBRARIES <lib>...])
#
# Builds one plugin as a MODULE library named contactid_plugin_<name>.so (the
# prefix is how the registry tells plugins from other files), with hidden
# visibility so that only the Boost.DLL alias of the factory is exported, and
# puts it in the build tree's plugin folder where the apps find it.
function(contactid_add_plugin)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "contactid_add_plugin needs NAME and SOURCES")
  endif()
  set(target contactid_plugin_${ARG_NAME})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE contactid::plugin_api ${ARG_LIBRARIES})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME ${target}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${CONTACTID_PLUGIN_OUTPUT_DIR})
  if(COMMAND contactid_warnings)
    contactid_warnings(${target})
  endif()
  set_property(GLOBAL APPEND PROPERTY CONTACTID_PLUGIN_TARGETS ${target})
  install(TARGETS ${target} LIBRARY DESTINATION ${CONTACTID_PLUGIN_SUBDIR})
endfunction()
