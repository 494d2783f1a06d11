# Project-wide compile flags: warnings as errors in project code only.
add_library(aerobat_flags INTERFACE)
target_compile_options(aerobat_flags INTERFACE -Wall -Wextra -Wpedantic -Werror)
if(AEROBAT_SANITIZER STREQUAL "asan")
  target_compile_options(aerobat_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(aerobat_flags INTERFACE -fsanitize=address,undefined)
elseif(AEROBAT_SANITIZER STREQUAL "tsan")
  target_compile_options(aerobat_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(aerobat_flags INTERFACE -fsanitize=thread)
elseif(AEROBAT_SANITIZER STREQUAL "fuzzer")
  # Preset fuzz (clang): coverage feedback for libFuzzer in project code, ASan+UBSan; only the
  # fuzz targets link the fuzzer itself (tests/fuzz/CMakeLists.txt).
  target_compile_options(aerobat_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(aerobat_flags INTERFACE -fsanitize=address,undefined)
elseif(NOT AEROBAT_SANITIZER STREQUAL "")
  message(FATAL_ERROR "AEROBAT_SANITIZER must be '', 'asan', 'tsan' or 'fuzzer', got '${AEROBAT_SANITIZER}'")
endif()

# aerobat_add_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates library aerobat_<name> with alias aerobat::<name>, headers in
# <name>/include/aerobat/<name>/ (DESIGN.md §1).
function(aerobat_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_SOURCES)
    # Header-only so far.
    add_library(aerobat_${name} INTERFACE)
    add_library(aerobat::${name} ALIAS aerobat_${name})
    target_include_directories(aerobat_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(aerobat_${name} INTERFACE ${ARG_PUBLIC_DEPS})
    return()
  endif()
  add_library(aerobat_${name} ${ARG_SOURCES})
  add_library(aerobat::${name} ALIAS aerobat_${name})
  target_include_directories(aerobat_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(aerobat_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE aerobat_flags ${ARG_PRIVATE_DEPS})
  # Sanitizer flags must reach every consumer too.
  if(NOT AEROBAT_SANITIZER STREQUAL "")
    target_link_libraries(aerobat_${name} INTERFACE aerobat_flags)
  endif()
endfunction()

# aerobat_add_gtest(<name> SOURCES ... LIBS ...): one test binary, tests discovered by ctest.
# A binary named in AEROBAT_REALTIME_CPU_TESTS gets RESOURCE_LOCK realtime_cpu on each of its
# tests: ctest -j never runs two of them at once (real-time timing next to a heavy flight on
# 2 cores is a flaky test).
function(aerobat_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE aerobat_flags ${ARG_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  set(props ENVIRONMENT "AEROBAT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(name IN_LIST AEROBAT_REALTIME_CPU_TESTS)
    list(APPEND props RESOURCE_LOCK realtime_cpu)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endfunction()
