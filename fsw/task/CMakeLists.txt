spinhold_fsw_library(spinhold_fsw_task_config SOURCES config_parser.cpp
  DEPENDS spinhold_fsw_common spinhold_fsw_modes spinhold_fsw_calibration)
# The task needs the H-infinity runtime and the generated design (fsw/hinf, issue 3); until they
# are in the tree the task, the binary and their tests are not configured.
if(EXISTS ${PROJECT_SOURCE_DIR}/fsw/hinf/generated/reference_controller.hpp)
  spinhold_fsw_library(spinhold_fsw_task SOURCES task.cpp
    DEPENDS spinhold_fsw_task_config spinhold_fsw_estimator spinhold_fsw_feedforward
            spinhold_fsw_reference spinhold_fsw_modes spinhold_fsw_hinf spinhold_fsw_can
            spinhold_fsw_checkpoint
            spinhold_fsw_calibration)
else()
  message(STATUS "spinhold: fsw/hinf not present: flight task, spinhold-fsw and their tests skipped")
endif()
