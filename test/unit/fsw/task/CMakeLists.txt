spinhold_gtest(test_fsw_task_config LABELS unit SOURCES test_config_parser.cpp LIBS spinhold_fsw_task_config)
target_compile_definitions(test_fsw_task_config PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(SPINHOLD_GROUND AND TARGET spinhold_fsw_task)
  # Against the in-process truth loop (sim/plant is ground code).
  spinhold_gtest(test_fsw_task LABELS unit SOURCES test_task_faults.cpp test_task_checkpoint.cpp
    LIBS spinhold_fsw_task spinhold_plant)
  target_compile_definitions(test_fsw_task PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# Counting global allocator: its own executable (it replaces operator new and malloc). Not in a
# sanitizer build, whose runtime owns malloc (the release build runs it).
if(SPINHOLD_GROUND AND TARGET spinhold_fsw_task AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  spinhold_gtest(test_fsw_task_no_heap LABELS unit SOURCES test_no_heap.cpp
    LIBS spinhold_fsw_task spinhold_plant)
  target_compile_definitions(test_fsw_task_no_heap PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
