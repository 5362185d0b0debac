cmake_minimum_required(VERSION 3.25)
project(zenith VERSION 0.1.0 LANGUAGES C CXX)

# Zenith: hardware-in-the-loop test bench for the controller of a 3RSR antenna.
# Presets (CMakePresets.json) pick the build type, sanitizers and -Werror.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ZENITH_WERROR "Treat warnings as errors" OFF)
option(ZENITH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(ZENITH_BUILD_TESTS "Build the test suite" ON)
option(ZENITH_BUILD_BENCHMARKS "Build the Google benchmarks" ON)

include(cmake/ZenithOptions.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Cyclone DDS and its IDL compiler: used by the plant, the controller and the bench; found here so
# that set-up problems show at the first configure.
find_package(CycloneDDS REQUIRED)
if(ZENITH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(ZENITH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

include(cmake/ZenithHelpers.cmake)

add_subdirectory(controller)
add_subdirectory(plant)
add_subdirectory(can_frames)
add_subdirectory(bench)
add_subdirectory(tools)
