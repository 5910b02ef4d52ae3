# Registry tests. The fixture plugins are built like contactid_add_plugin
# builds real ones (MODULE, no prefix, hidden visibility, plugin_api only) but
# into folders of this build directory, never the real plugin folder, and are
# not installed.
set(REGISTRY_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
set(REGISTRY_FIXTURE_TARGETS "")

# registry_fixture(TARGET <t> NAME <file name after the prefix> FOLDER <sub>
#                  SOURCE <src> [DEFINITIONS <def>...])
function(registry_fixture)
  cmake_parse_arguments(ARG "" "TARGET;NAME;FOLDER;SOURCE" "DEFINITIONS" ${ARGN})
  set(target registry_fixture_${ARG_TARGET})
  add_library(${target} MODULE fixtures/${ARG_SOURCE})
  target_link_libraries(${target} PRIVATE contactid::plugin_api)
  target_compile_definitions(${target} PRIVATE ${ARG_DEFINITIONS})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME contactid_plugin_${ARG_NAME}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${REGISTRY_FIXTURE_DIR}/${ARG_FOLDER})
  contactid_warnings(${target})
  set(REGISTRY_FIXTURE_TARGETS ${REGISTRY_FIXTURE_TARGETS} ${target} PARENT_SCOPE)
endfunction()

# good/: loadable plugins (one of which cannot build objects).
registry_fixture(TARGET point_on_plane NAME test_point_on_plane FOLDER good
                 SOURCE point_on_plane.cpp)
registry_fixture(TARGET fixed_in_object NAME test_fixed_in_object FOLDER good
                 SOURCE fixed_in_object.cpp)
registry_fixture(TARGET factory_throws NAME test_factory_throws FOLDER good
                 SOURCE factory_throws.cpp)
# dup/: another test_point_on_plane, told apart by its description.
registry_fixture(TARGET dup_point_on_plane NAME test_point_on_plane FOLDER dup
                 SOURCE point_on_plane.cpp
                 DEFINITIONS [[FIXTURE_DESCRIPTION="duplicate copy (registry test fixture)"]])
# bad/: every file here must be refused for its own reason.
registry_fixture(TARGET no_alias NAME no_alias FOLDER bad SOURCE no_alias.cpp)
foreach(variant wrong_abi no_factory bad_kind null_descriptor entry_throws bad_exact wide_exact)
  string(TOUPPER ${variant} upper)
  registry_fixture(TARGET ${variant} NAME ${variant} FOLDER bad SOURCE bad_entry.cpp
                   DEFINITIONS FIXTURE_${upper} FIXTURE_NAME="test_${variant}")
endforeach()
# Not libraries at all; the second does not even have the plugin prefix and
# must be ignored rather than refused.
file(WRITE ${REGISTRY_FIXTURE_DIR}/bad/contactid_plugin_garbage.so "this is a text file\n")
file(WRITE ${REGISTRY_FIXTURE_DIR}/bad/libunrelated.so "not a plugin candidate\n")

get_target_property(REGISTRY_EIGEN_INCLUDE Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET REGISTRY_EIGEN_INCLUDE 0 REGISTRY_EIGEN_INCLUDE)

contactid_test(NAME test_registry
  SOURCES
    test_loading.cpp
    test_search_path.cpp
    test_lifetime.cpp
    test_late_plugin.cpp
  LIBRARIES contactid_registry ${CMAKE_DL_LIBS})
target_compile_definitions(test_registry PRIVATE
  FIXTURE_GOOD_DIR="${REGISTRY_FIXTURE_DIR}/good"
  FIXTURE_BAD_DIR="${REGISTRY_FIXTURE_DIR}/bad"
  FIXTURE_DUP_DIR="${REGISTRY_FIXTURE_DIR}/dup"
  LATE_PLUGIN_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/fixtures/late_plugin.cpp"
  CONTACTID_TEST_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
  CONTACTID_TEST_NM="${CMAKE_NM}"
  CONTACTID_CORE_INCLUDE_DIR="${PROJECT_SOURCE_DIR}/core/include"
  CONTACTID_EIGEN_INCLUDE_DIR="${REGISTRY_EIGEN_INCLUDE}"
  CONTACTID_BOOST_INCLUDE_DIR="${Boost_INCLUDE_DIRS}"
  CONTACTID_PLUGIN_API_DIR="$<TARGET_FILE_DIR:contactid_plugin_api>")
add_dependencies(test_registry ${REGISTRY_FIXTURE_TARGETS})
