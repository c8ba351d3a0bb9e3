find_package(ZLIB REQUIRED)  # zlib's crc32: the independent route for CKP-02
spinhold_gtest(test_fsw_checkpoint LABELS unit SOURCES test_checkpoint.cpp
  LIBS spinhold_fsw_checkpoint ZLIB::ZLIB)
