# The installable package: the export set that core/ and registry/ add their
# libraries to, the package configuration and version files, and the CMake
# helpers an outside plugin project uses (see docs/writing-a-plugin.md).
#
# Layout under the prefix (the apps find their plugins at
# <exe>/../lib/contactid/plugins, so these folders are fixed, not
# GNUInstallDirs'):
#   bin/                      contactid-estimate, contactid-simulate, ...
#   include/contactid/        core and registry headers
#   lib/                      libcontactid_{plugin_api,core,registry}.so
#   lib/contactid/plugins/    the plugins
#   lib/cmake/contactid/      contactidConfig.cmake, contactidConfigVersion.cmake,
#                             contactidTargets.cmake, the helpers
include(CMakePackageConfigHelpers)

set(CONTACTID_INSTALL_BINDIR bin)
set(CONTACTID_INSTALL_LIBDIR lib)
set(CONTACTID_INSTALL_CMAKEDIR lib/cmake/contactid)
set(CONTACTID_BOOST_MIN_VERSION 1.74)

# The ABI version the installed headers declare, for the config's
# contactid_PLUGIN_ABI_VERSION: read from the header so it cannot disagree.
file(STRINGS ${PROJECT_SOURCE_DIR}/core/include/contactid/plugin_api.hpp _abi_line
     REGEX "kPluginAbiVersion = [0-9]+")
string(REGEX REPLACE ".*kPluginAbiVersion = ([0-9]+).*" "\\1" CONTACTID_PLUGIN_ABI_VERSION
       "${_abi_line}")
if(NOT CONTACTID_PLUGIN_ABI_VERSION MATCHES "^[0-9]+$")
  message(FATAL_ERROR "cannot read kPluginAbiVersion from core/include/contactid/plugin_api.hpp")
endif()

install(EXPORT contactidTargets
  NAMESPACE contactid::
  FILE contactidTargets.cmake
  DESTINATION ${CONTACTID_INSTALL_CMAKEDIR})

configure_package_config_file(
  ${CMAKE_CURRENT_LIST_DIR}/contactidConfig.cmake.in
  ${PROJECT_BINARY_DIR}/package/contactidConfig.cmake
  INSTALL_DESTINATION ${CONTACTID_INSTALL_CMAKEDIR}
  PATH_VARS CONTACTID_PLUGIN_SUBDIR CONTACTID_INSTALL_BINDIR CONTACTID_INSTALL_LIBDIR)
# 0.x: a minor release may change the API; the plugin ABI has its own
# version, checked by the registry at load time.
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/package/contactidConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)

install(FILES
  ${PROJECT_BINARY_DIR}/package/contactidConfig.cmake
  ${PROJECT_BINARY_DIR}/package/contactidConfigVersion.cmake
  ${CMAKE_CURRENT_LIST_DIR}/ContactidPlugin.cmake
  ${CMAKE_CURRENT_LIST_DIR}/ContactidWarnings.cmake
  DESTINATION ${CONTACTID_INSTALL_CMAKEDIR})
