# Flight-code rules checked on the sources (docs/fsw.md, "Rules"): run as
#   cmake -DROOT=<repo> -P check_fsw_sources.cmake
# 1. No OS, Linux or forbidden library header in fsw/ or in the board support's frame type
#    (bsp/can_frame.hpp, which flight code includes): every <...> include must be on the
#    allow-list below (freestanding-safe C++ headers and Eigen). Of bsp/, flight libraries
#    include only that frame type; no "sim/" include. fsw/app (the binary) may include bsp/.
# 2. No obviously unbounded loop in the flight libraries: `for (;;)`, `while (true)` and
#    `while (1)` are refused outside fsw/app (whose scheduler loops run forever by
#    design). Bounded loops are reviewed (docs/fsw.md); the callgraph test covers recursion.
# 3. Layers: nothing in bsp/ includes fsw/ or sim/ (the board support is the lowest layer).
cmake_minimum_required(VERSION 3.25)
set(allowed
  algorithm array bit cfloat charconv climits cmath cstddef cstdint cstring initializer_list
  limits numeric optional span type_traits utility)
file(GLOB_RECURSE files "${ROOT}/fsw/*.hpp" "${ROOT}/fsw/*.cpp")
list(APPEND files "${ROOT}/bsp/can_frame.hpp")
set(problems "")
foreach(f IN LISTS files)
  file(RELATIVE_PATH rel "${ROOT}" "${f}")
  file(STRINGS "${f}" lines)
  set(n 0)
  string(FIND "${rel}" "fsw/app/" in_app)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*<([^>]+)>")
      set(h "${CMAKE_MATCH_1}")
      if(NOT h MATCHES "^Eigen/" AND NOT h IN_LIST allowed)
        string(APPEND problems "${rel}:${n}: header <${h}> is not allowed in flight code\n")
      endif()
    endif()
    if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"((bsp|sim)/[^\"]*)\"" AND NOT in_app EQUAL 0)
      set(inc "${CMAKE_MATCH_1}")  # (expanded only now: the match is set by the line above)
      if(NOT inc STREQUAL "bsp/can_frame.hpp")
        string(APPEND problems "${rel}:${n}: flight libraries must not include ${inc}\n")
      endif()
    endif()
    if(NOT in_app EQUAL 0 AND line MATCHES "for[ \t]*\\([ \t]*;[ \t]*;[ \t]*\\)|while[ \t]*\\([ \t]*(true|1)[ \t]*\\)")
      string(APPEND problems "${rel}:${n}: unbounded loop form in a flight library\n")
    endif()
  endforeach()
endforeach()
file(GLOB_RECURSE bsp_files "${ROOT}/bsp/*.hpp" "${ROOT}/bsp/*.cpp")
foreach(f IN LISTS bsp_files)
  file(RELATIVE_PATH rel "${ROOT}" "${f}")
  file(STRINGS "${f}" lines)
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"(fsw|sim)/")
      string(APPEND problems "${rel}:${n}: the board support must not include ${CMAKE_MATCH_1}/ (upward)\n")
    endif()
  endforeach()
endforeach()
list(LENGTH files count)
list(LENGTH bsp_files bsp_count)
if(problems)
  message(FATAL_ERROR "flight-code source rules violated:\n${problems}")
endif()
message(STATUS "flight-code source rules: ${count} flight files and ${bsp_count} bsp files checked, no violation")
