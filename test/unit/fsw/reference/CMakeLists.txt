spinhold_gtest(test_fsw_reference LABELS unit SOURCES test_torque_free.cpp test_spin_ident.cpp
  LIBS spinhold_fsw_reference)
