# Flight code. Each component is a small static library with its own tests under test/unit/fsw.
add_library(spinhold_fsw_common INTERFACE)
target_include_directories(spinhold_fsw_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_fsw_common INTERFACE Eigen3::Eigen)

# Mass-property model of the drilled body (docs/model.md, docs/sdd/massprops.md).
spinhold_fsw_library(spinhold_fsw_massprops
  SOURCES massprops/model.cpp massprops/profiles.cpp
  DEPENDS spinhold_fsw_common)
add_subdirectory(can)
add_subdirectory(rategroup)
add_subdirectory(reference)
add_subdirectory(feedforward)
add_subdirectory(modes)
add_subdirectory(estimator)
add_subdirectory(task)
add_subdirectory(hinf)
add_subdirectory(app)
