if(NOT TARGET spinhold_fsw_task)
  return()
endif()
spinhold_gtest(test_closed_loop LABELS integration SOURCES test_closed_loop.cpp
  LIBS spinhold_fsw_task spinhold_plant)
target_compile_definitions(test_closed_loop PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
spinhold_gtest(test_spin_ident_loop LABELS integration SOURCES test_spin_ident_loop.cpp
  LIBS spinhold_fsw_task spinhold_plant)
target_compile_definitions(test_spin_ident_loop PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
spinhold_gtest(test_calibration_loop LABELS integration SOURCES test_calibration_loop.cpp
  LIBS spinhold_fsw_task spinhold_plant)
target_compile_definitions(test_calibration_loop PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
