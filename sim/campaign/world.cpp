#include "sim/campaign/world.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#if SPINHOLD_WITH_MPI
// The C interface only (OpenMPI's C++ bindings are deprecated and not warning-clean).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace spinhold::campaign {

bool mpi_built() { return SPINHOLD_WITH_MPI != 0; }

World start_world() {
  World w;
#if SPINHOLD_WITH_MPI
  if (std::getenv("OMPI_COMM_WORLD_SIZE") == nullptr && std::getenv("PMI_SIZE") == nullptr)
    return w;
  if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("MPI_Init failed");
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
#endif
  return w;
}

void finish_world(const World& w) {
#if SPINHOLD_WITH_MPI
  int up = 0;
  MPI_Initialized(&up);
  if (up != 0 && w.size >= 1) MPI_Finalize();
#else
  (void)w;
#endif
}

std::vector<RunResult> gather(const World& w, const CampaignInfo& info,
                              const std::vector<RunResult>& mine) {
  if (w.size == 1) return mine;
#if SPINHOLD_WITH_MPI
  const std::string text = format_jsonl(info, mine);
  int len = static_cast<int>(text.size());
  std::vector<int> lens(static_cast<std::size_t>(w.size), 0);
  MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(static_cast<std::size_t>(w.size), 0);
  long long total = 0;
  for (std::size_t r = 0; r < lens.size(); ++r) {
    offsets[r] = static_cast<int>(total);
    total += lens[r];
  }
  if (total > 2147483647LL) throw std::runtime_error("MPI gather: results exceed 2 GiB");
  std::string all(w.rank == 0 ? static_cast<std::size_t>(total) : 0, '\0');
  MPI_Gatherv(text.data(), len, MPI_CHAR, all.data(), lens.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<RunResult> out;
  if (w.rank != 0) return out;
  std::istringstream in(all);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(result_from_json(nlohmann::json::parse(line), info.drawn));
  std::stable_sort(out.begin(), out.end(),
                   [](const RunResult& a, const RunResult& b) { return a.index < b.index; });
  return out;
#else
  (void)info;
  throw std::logic_error("gather over several ranks without the MPI build");
#endif
}

}  // namespace spinhold::campaign
