# ctest driver for XC-02 (docs/sdd/cross.md): a cross build must not compile against or link
# with anything from the host's multiarch directories. Scans the generated build rules and the
# cache (where every find_* result lands) for them.
#   cmake -DBUILD_DIR=... -DHOST_TRIPLE=x86_64-linux-gnu -P check_no_host_paths.cmake
set(patterns "/usr/lib/${HOST_TRIPLE}" "/lib/${HOST_TRIPLE}" "/usr/include/${HOST_TRIPLE}"
             "/usr/lib/gcc/${HOST_TRIPLE}")
set(found "")
foreach(file build.ninja CMakeCache.txt)
  if(NOT EXISTS "${BUILD_DIR}/${file}")
    message(FATAL_ERROR "${BUILD_DIR}/${file} missing: is this a Ninja build (the presets)?")
  endif()
  file(STRINGS "${BUILD_DIR}/${file}" lines)
  foreach(line IN LISTS lines)
    foreach(p IN LISTS patterns)
      string(FIND "${line}" "${p}" at)
      if(NOT at EQUAL -1)
        string(SUBSTRING "${line}" 0 200 shown)
        list(APPEND found "${file}: ${shown}")
        break()
      endif()
    endforeach()
  endforeach()
endforeach()
if(found)
  list(JOIN found "\n  " shown)
  message(FATAL_ERROR "host paths in the cross build (${HOST_TRIPLE}):\n  ${shown}")
endif()
message("no ${HOST_TRIPLE} path in ${BUILD_DIR}/build.ninja or CMakeCache.txt")
