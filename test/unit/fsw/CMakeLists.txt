spinhold_gtest(test_fsw_common LABELS unit SOURCES test_linalg.cpp LIBS spinhold_fsw_common)
add_subdirectory(massprops)
add_subdirectory(reference)
add_subdirectory(feedforward)
