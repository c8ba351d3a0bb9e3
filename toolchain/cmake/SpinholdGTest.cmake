# GoogleTest from Debian: the prebuilt libgtest on the host, or Debian's googletest sources
# (/usr/src/googletest) compiled for the target in a cross build.
#
# spinhold_gtest(name LABELS l1 [l2...] SOURCES ... [LIBS ...])
#   one test executable, each TEST registered with ctest under the given labels.

include(GoogleTest)

if(CMAKE_CROSSCOMPILING)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/_googletest EXCLUDE_FROM_ALL)
  add_library(GTest::gtest ALIAS gtest)
  add_library(GTest::gtest_main ALIAS gtest_main)
else()
  find_package(GTest REQUIRED)
endif()

function(spinhold_gtest name)
  cmake_parse_arguments(ARG "" "" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  spinhold_warnings(${name})
  # Tests are discovered when ctest runs (PRE_TEST), so a cross build lists them through
  # CMAKE_CROSSCOMPILING_EMULATOR and the VM runs the binaries it already has.
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS "${ARG_LABELS}")
endfunction()
