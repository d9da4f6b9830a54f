cmake_minimum_required(VERSION 3.25)
project(wheelset_track LANGUAGES CXX VERSION 0.2.0)

# Release by default: the solvers are numerical kernels and the benchmarks mean nothing in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(WHEELSET_WERROR "Treat compiler warnings as errors" ON)
add_compile_options(-Wall -Wextra -Wpedantic)
if(WHEELSET_WERROR)
  add_compile_options(-Werror)
endif()

# Fuzz targets (tests/fuzz, scripts/fuzz.sh): libFuzzer needs clang. Everything is instrumented
# for coverage and built with ASan + UBSan (any UB aborts), so a finding in the library counts.
option(WHEELSET_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(WHEELSET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WHEELSET_FUZZ=ON needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED CONFIG)
# Eigen under MPL-2.0 only: any of its LGPL parts (e.g. the AMD ordering) fails to compile, so
# that the licence of what we distribute stays the one NOTICE states.
add_compile_definitions(EIGEN_MPL2_ONLY)
find_package(nlohmann_json 3 REQUIRED CONFIG)

enable_testing()

add_subdirectory(solver)
add_subdirectory(optimiser)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(clients)
add_subdirectory(server/packaging/licensing)  # the third-party licence texts of the programs above
include(server/packaging/install.cmake)  # install rules and the .deb (CPack): after the programs
add_subdirectory(tests)
add_subdirectory(tests/fuzz)
