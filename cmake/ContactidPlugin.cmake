# contactid_add_plugin(NAME <name> SOURCES <src>... [LIBRARIES <lib>...])
#
# Builds one plugin as a MODULE library named contactid_plugin_<name>.so (the
# prefix is how the registry tells plugins from other files), with hidden
# visibility so that only the Boost.DLL alias of the factory is exported, and
# installs it in <prefix>/lib/contactid/plugins, where an installed
# contactid-estimate looks (<exe>/../lib/contactid/plugins).
#
# The same file serves both uses:
# * in the contactid tree, where the plugin lands in the build tree's plugin
#   folder (CONTACTID_PLUGIN_OUTPUT_DIR), beside the apps' bin/;
# * in an outside project after find_package(contactid), which includes it
#   from the installed package; there the plugin lands in
#   <project build>/plugins, a folder holding only that project's plugins,
#   ready for `contactid-estimate --plugins <build>/plugins`.
#
# Variables it reads (all optional):
#   CONTACTID_PLUGIN_OUTPUT_DIR  where the built library is written
#   CONTACTID_PLUGIN_SUBDIR      install destination, relative to the prefix
#   CONTACTID_LIBRARY_DIR        the installed contactid libraries, added to
#                                the plugin's install RPATH (outside projects)

function(contactid_add_plugin)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "contactid_add_plugin needs NAME and SOURCES")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "contactid_add_plugin: unknown arguments ${ARG_UNPARSED_ARGUMENTS}; "
                        "it takes NAME, SOURCES and LIBRARIES")
  endif()
  set(install_dir ${CONTACTID_PLUGIN_SUBDIR})
  if(NOT install_dir)
    set(install_dir lib/contactid/plugins)
  endif()
  set(output_dir ${CONTACTID_PLUGIN_OUTPUT_DIR})
  if(NOT output_dir)
    set(output_dir ${PROJECT_BINARY_DIR}/plugins)
  endif()
  set(target contactid_plugin_${ARG_NAME})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE contactid::plugin_api ${ARG_LIBRARIES})
  # Installed plugins sit in <prefix>/lib/contactid/plugins, two levels below
  # the folder of libcontactid_plugin_api.so; the estimator has that library
  # loaded already, the RPATH lets ldd and other hosts resolve it too.
  set(rpath "$ORIGIN/../..")
  if(CONTACTID_LIBRARY_DIR)
    list(APPEND rpath ${CONTACTID_LIBRARY_DIR})
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME ${target}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${output_dir}
    INSTALL_RPATH "${rpath}")
  # A symbol the plugin uses but nothing defines (say, Eigen's cross() without
  # <Eigen/Geometry>) fails the link here instead of the load at run time.
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    target_link_options(${target} PRIVATE LINKER:--no-undefined)
  endif()
  if(COMMAND contactid_warnings)
    contactid_warnings(${target})
  endif()
  set_property(GLOBAL APPEND PROPERTY CONTACTID_PLUGIN_TARGETS ${target})
  install(TARGETS ${target} LIBRARY DESTINATION ${install_dir})
endfunction()
