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
add_subdirectory(estimator)
add_subdirectory(task)
add_subdirectory(hinf)
add_subdirectory(app)
