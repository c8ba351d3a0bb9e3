#pragma once
// Running one campaign as several MPI ranks (CMP-16): under `mpirun -n R` each rank runs the
// indices k = rank (mod R) and rank 0 gathers every result and writes the outputs. Without
// the MPI build (or not started by mpirun) there is one rank.
#include <vector>

#include "sim/campaign/report.hpp"
#include "sim/campaign/runner.hpp"

namespace spinhold::campaign {

struct World {
  int rank{0};
  int size{1};
};

/// True if this binary was built with MPI (SPINHOLD_WITH_MPI).
bool mpi_built();
/// Starts MPI when the process was launched by an MPI launcher (OMPI_COMM_WORLD_SIZE or
/// PMI_SIZE set) and the binary has MPI; else the one-rank world. Call finish() before exit.
World start_world();
void finish_world(const World& w);
/// Gathers every rank's results at rank 0 in run order (others get an empty list). Results
/// travel as runs.jsonl lines: doubles round-trip exactly, so the files rank 0 writes are the
/// bytes one process writes.
std::vector<RunResult> gather(const World& w, const CampaignInfo& info,
                              const std::vector<RunResult>& mine);

}  // namespace spinhold::campaign
