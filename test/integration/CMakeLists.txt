add_subdirectory(massprops)
add_subdirectory(cli)
