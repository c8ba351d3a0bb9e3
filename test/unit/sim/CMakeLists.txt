add_subdirectory(plant)
add_subdirectory(simulator)
add_subdirectory(scenario)
add_subdirectory(synth)
