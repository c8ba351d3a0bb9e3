# Glover–McFarlane H∞ loop-shaping synthesis on SLICOT (ground only).
find_package(LAPACK REQUIRED)
find_package(Threads REQUIRED)
find_library(SLICOT_LIBRARY NAMES slicot REQUIRED)

add_library(spinhold_synth STATIC design.cpp design_file.cpp lti.cpp slicot.cpp header.cpp output.cpp plotter.cpp robustness.cpp)
target_include_directories(spinhold_synth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_synth
  PUBLIC Eigen3::Eigen spinhold_fsw_hinf
  PRIVATE spinhold_scenario spinhold_fsw_massprops spinhold_toml nlohmann_json::nlohmann_json ${SLICOT_LIBRARY} ${LAPACK_LIBRARIES} gfortran Threads::Threads)
target_link_libraries(spinhold_synth PUBLIC nlohmann_json::nlohmann_json)
spinhold_warnings(spinhold_synth)
