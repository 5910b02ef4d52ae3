cmake_minimum_required(VERSION 3.25)
project(contactid VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every artefact lands in one predictable tree: build/bin for the apps and
# build/lib/contactid/plugins for the plugins, the same relative layout as an
# install, so the estimator finds its plugins next to itself in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CONTACTID_PLUGIN_SUBDIR lib/contactid/plugins)
set(CONTACTID_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/${CONTACTID_PLUGIN_SUBDIR})

option(CONTACTID_BUILD_TESTS "Build the unit tests" ON)
option(CONTACTID_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ContactidWarnings)
include(ContactidPlugin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(core)
add_subdirectory(registry)
add_subdirectory(plugins)
add_subdirectory(apps)

# Install and export: `cmake --install` gives a package that outside projects
# use with find_package(contactid) to build plugins (cmake/ContactidInstall.cmake).
include(ContactidInstall)

if(CONTACTID_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
