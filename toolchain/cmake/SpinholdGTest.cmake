# GoogleTest from Debian: the prebuilt libgtest on the host, or Debian's googletest sources
# (/usr/src/googletest) compiled for the target in a cross build.
#
# spinhold_gtest(name LABELS l1 [l2...] SOURCES ... [LIBS ...])
#   one test executable, each TEST registered with ctest under the given labels; a cross build
#   adds the label `cross`. In a build without the ground tools (SPINHOLD_GROUND OFF, the cross
#   default) a test that links a spinhold library which is not built there (a ground library
#   under sim/) is left out, with a configure message naming it (docs/sdd/cross.md XC-07).

include(GoogleTest)

if(CMAKE_CROSSCOMPILING)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  if(NOT EXISTS /usr/src/googletest/CMakeLists.txt)
    message(FATAL_ERROR "spinhold: cross build needs Debian's googletest sources in "
      "/usr/src/googletest (package googletest: toolchain/bootstrap-deps.sh core)")
  endif()
  # SYSTEM: gtest's headers are not held to the project's warnings-as-errors.
  # googletest itself defines the GTest::gtest and GTest::gtest_main aliases.
  add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/_googletest EXCLUDE_FROM_ALL SYSTEM)
else()
  find_package(GTest REQUIRED)
endif()

function(spinhold_gtest name)
  cmake_parse_arguments(ARG "" "" "LABELS;SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABELS)
    message(FATAL_ERROR "spinhold_gtest(${name}): LABELS missing (unit, integration or hil)")
  endif()
  if(NOT SPINHOLD_GROUND)
    foreach(lib IN LISTS ARG_LIBS)
      if(lib MATCHES "^spinhold" AND NOT TARGET ${lib})
        message(STATUS "spinhold: test ${name} not built for this target: it needs ${lib}, "
          "which is not built here (ground code)")
        return()
      endif()
    endforeach()
  endif()
  if(CMAKE_CROSSCOMPILING)
    list(APPEND ARG_LABELS cross)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  spinhold_warnings(${name})
  # Tests are discovered when ctest runs (PRE_TEST), so a cross build lists them through
  # CMAKE_CROSSCOMPILING_EMULATOR and the VM runs the binaries it already has.
  # gtest_discover_tests flattens a list-valued property (LABELS "unit;cross" would become
  # LABELS unit plus a property named cross), so it gets the first label and the full list is
  # set afterwards by a ctest include file read after the discovered tests.
  list(GET ARG_LABELS 0 first_label)
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS ${first_label})
  list(LENGTH ARG_LABELS n_labels)
  if(n_labels GREATER 1)
    set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
    file(WRITE ${labels_file}
      "if(DEFINED ${name}_TESTS)\n"
      "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
  endif()
endfunction()
