cmake_minimum_required(VERSION 3.22)
project(aerobat VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Release uses -O2 (not CMake's default -O3): the brief's build standard.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(AEROBAT_BUILD_TESTS "Build unit and integration tests" ON)
option(AEROBAT_BUILD_BENCH "Build Google Benchmark binaries" ON)
set(AEROBAT_SANITIZER "" CACHE STRING "Sanitizer build: '', 'asan' (ASan+UBSan) or 'tsan'")

include(cmake/AerobatDependencies.cmake)
include(cmake/AerobatModule.cmake)

add_subdirectory(core)
add_subdirectory(middleware)
add_subdirectory(sim)
add_subdirectory(estimation)
add_subdirectory(mapping)
add_subdirectory(planning)
add_subdirectory(control)
add_subdirectory(apps)

if(AEROBAT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
