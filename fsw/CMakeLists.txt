# Flight code. Each component is a small static library with its own CMakeLists.txt and its
# tests under test/unit/fsw (docs/fsw.md, "Layout").
add_subdirectory(common)
add_subdirectory(massprops)
add_subdirectory(can)
add_subdirectory(rategroup)
add_subdirectory(reference)
add_subdirectory(feedforward)
add_subdirectory(calibration)
add_subdirectory(modes)
add_subdirectory(checkpoint)
add_subdirectory(estimator)
add_subdirectory(task)
add_subdirectory(hinf)
add_subdirectory(app)

# Optimisation of the flight libraries in a GCC release build (docs/performance.md, "Flight
# cycle"). The cycle is straight-line code run once per period, so its time is its
# instructions plus the instruction-cache misses of fetching its code again each cycle. -O2
# makes less code than -O3 (no loop versioning, peeling or unswitching); the inlining limit
# for functions declared inline is -O3's, so that Eigen's small expression functions are
# still inlined (the cycle runs 14 % more instructions than at -O3, plain -O2 30 %). No
# effect on results: neither flag changes floating-point semantics.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  foreach(dir IN ITEMS common massprops can rategroup reference feedforward calibration modes
                       checkpoint estimator task hinf)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t IN LISTS targets)
      get_target_property(type ${t} TYPE)
      if(type STREQUAL "STATIC_LIBRARY")
        target_compile_options(${t} PRIVATE
          $<$<CONFIG:Release>:-O2 --param=max-inline-insns-single=200>)
      endif()
    endforeach()
  endforeach()
endif()
