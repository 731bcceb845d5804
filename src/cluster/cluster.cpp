// What Cluster (mpi_runner.h) does the same way with and without MPI; the rest is in
// mpi_runner.cpp (MPI build) or cluster_local.cpp (this process alone).
#include <cstdlib>

#include "cluster/mpi_runner.h"
#include "common/error.h"

namespace uamc {

void Cluster::refuse_unconnected_launch() const {
  long launched = 1;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* e = std::getenv(v)) launched = std::max(launched, std::strtol(e, nullptr, 10));
  if (launched > 1 && size() != launched)
    throw InputError(InputProblem{{"mpirun", 0, 0}, "", std::to_string(launched) + " processes",
                                  size() == 1 ? "this uamc runs without MPI (it would run the whole campaign in each "
                                                "process): build it with -DUAMC_WITH_MPI=ON (cmake --preset mpi) to run "
                                                "under mpirun"
                                              : "one MPI world of that size (is uamc built with the launcher's MPI?)"});
}

RunSummary Cluster::run_campaign(const Campaign& c, const RunOptions& opt) {
  RunSummary s;
  run(c, opt, [&](const RunOptions& o) { s = uamc::run_campaign(c, o); });
  return s;
}

}  // namespace uamc
