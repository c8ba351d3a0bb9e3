spinhold_gtest(test_bsp LABELS unit SOURCES test_memory_bus.cpp test_clock_rt.cpp test_socketcan_host.cpp
  test_stop_file.cpp test_checkpoint_store.cpp LIBS spinhold_bsp spinhold_fsw_can spinhold_fsw_checkpoint)
