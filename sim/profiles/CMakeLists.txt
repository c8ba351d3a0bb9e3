# Drill and stored-fraction profiles with the exact extraction state they imply, and the
# reference case (docs/sdd/massprops.md, MP-2x): ground truth for the plant, the scenarios and
# the tests, on the flight mass model. Pure C++, built in every build (the flight code's unit
# tests and the cross trace use it too).
add_library(spinhold_profiles STATIC profiles.cpp)
target_include_directories(spinhold_profiles PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_profiles PUBLIC spinhold_fsw_massprops)
spinhold_warnings(spinhold_profiles)
