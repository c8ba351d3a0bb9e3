add_subdirectory(massprops)
