add_subdirectory(massprops)
add_subdirectory(cli)
add_subdirectory(synth)
add_subdirectory(closedloop)
