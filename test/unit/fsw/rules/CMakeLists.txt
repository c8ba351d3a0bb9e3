# Flight-code rules checked by tests (docs/fsw.md, "Rules"; requirements TSK-3x).
add_test(NAME fsw_rules_sources
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fsw_sources.cmake)
set_tests_properties(fsw_rules_sources PROPERTIES LABELS unit)

if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT CMAKE_CROSSCOMPILING)
  # Every flight source compiled at -O0 with GCC's call-graph output; the checker refuses
  # any cycle. Built with the flight rules, like the real libraries.
  file(GLOB_RECURSE _fsw_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fsw/*.cpp)
  if(NOT TARGET spinhold_fsw_task)  # the task and the binary need fsw/hinf
    list(FILTER _fsw_sources EXCLUDE REGEX "fsw/(task/task|app/main)\\.cpp$")
  endif()
  add_library(spinhold_fsw_callgraph OBJECT ${_fsw_sources})
  target_include_directories(spinhold_fsw_callgraph PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(spinhold_fsw_callgraph PRIVATE Eigen3::Eigen)
  target_compile_definitions(spinhold_fsw_callgraph PRIVATE SPINHOLD_VERSION="${PROJECT_VERSION}")  # fsw/app/main.cpp
  target_compile_options(spinhold_fsw_callgraph PRIVATE -O0 -fcallgraph-info=su -fno-exceptions -fno-rtti)
  # ccache does not reproduce the .ci side outputs on a cache hit: compile these directly.
  # With -flto GCC writes no call graph (only IR), so never link-time-optimise these.
  set_target_properties(spinhold_fsw_callgraph PROPERTIES CXX_COMPILER_LAUNCHER ""
                        INTERPROCEDURAL_OPTIMIZATION OFF)
  add_executable(fsw_callgraph_check check_callgraph.cpp)
  add_dependencies(fsw_callgraph_check spinhold_fsw_callgraph)
  add_test(NAME fsw_rules_no_recursion
    COMMAND fsw_callgraph_check ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/spinhold_fsw_callgraph.dir)
  set_tests_properties(fsw_rules_no_recursion PROPERTIES LABELS unit)
endif()

if(TARGET fsw_callgraph_check)
  # Self-test: the checker must report a known mutual and a self recursion.
  add_library(spinhold_callgraph_selftest OBJECT selftest/recursive.cpp)
  target_compile_options(spinhold_callgraph_selftest PRIVATE -O0 -fcallgraph-info=su)
  set_target_properties(spinhold_callgraph_selftest PROPERTIES CXX_COMPILER_LAUNCHER ""
                        INTERPROCEDURAL_OPTIMIZATION OFF)
  add_dependencies(fsw_callgraph_check spinhold_callgraph_selftest)
  add_test(NAME fsw_rules_callgraph_selftest
    COMMAND fsw_callgraph_check ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/spinhold_callgraph_selftest.dir)
  set_tests_properties(fsw_rules_callgraph_selftest PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION " 2 recursive cycles")
endif()
