# Robustness campaigns (docs/campaign.md): campaign files, the runs' draws, the thread pool,
# the output folder; `spinhold campaign` is sim/cli/cmd_campaign.cpp.
find_package(Threads REQUIRED)
add_library(spinhold_campaign STATIC spec.cpp resolve.cpp runner.cpp report.cpp world.cpp acceptance.cpp
  goals.cpp)
target_include_directories(spinhold_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_campaign PUBLIC spinhold_simulator spinhold_scenario
  spinhold_toml nlohmann_json::nlohmann_json Threads::Threads)
spinhold_warnings(spinhold_campaign)
# MPI (Debian's OpenMPI) is optional: found, `mpirun -n R spinhold campaign` splits the runs
# over ranks (CMP-16); not found, the campaign runs as one process. CI builds it.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  message(STATUS "spinhold: MPI found (${MPI_CXX_VERSION}), campaigns run over ranks")
  target_link_libraries(spinhold_campaign PRIVATE MPI::MPI_CXX)
  target_compile_definitions(spinhold_campaign PRIVATE SPINHOLD_WITH_MPI=1)
else()
  message(STATUS "spinhold: MPI not found, campaigns run as one process (libopenmpi-dev)")
  target_compile_definitions(spinhold_campaign PRIVATE SPINHOLD_WITH_MPI=0)
endif()
target_sources(spinhold_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cli/cmd_campaign.cpp)
target_link_libraries(spinhold_cli PUBLIC spinhold_campaign)
