spinhold_fsw_library(spinhold_fsw_task_config SOURCES config_parser.cpp
  DEPENDS spinhold_fsw_common spinhold_fsw_modes)
spinhold_fsw_library(spinhold_fsw_task SOURCES task.cpp
  DEPENDS spinhold_fsw_task_config spinhold_fsw_estimator spinhold_fsw_feedforward
          spinhold_fsw_reference spinhold_fsw_modes spinhold_fsw_hinf spinhold_fsw_can)
