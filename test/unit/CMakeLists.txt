add_subdirectory(fsw)
