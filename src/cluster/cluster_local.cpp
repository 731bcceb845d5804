// Cluster (mpi_runner.h) without MPI: this process alone, rank 0 of 1.
#include "cluster/mpi_runner.h"

namespace uamc {

struct Cluster::State {
  DistributedStats stats;  // stays empty: nothing is distributed
};

Cluster::Cluster(int&, char**&) : state_(std::make_unique<State>()) {}
Cluster::~Cluster() = default;

int Cluster::rank() const { return 0; }
int Cluster::size() const { return 1; }

void Cluster::agree_or_throw(std::exception_ptr local_error) const {
  if (local_error) std::rethrow_exception(local_error);
}

TrialExecutor Cluster::executor() { return {}; }
void Cluster::serve(const JobDecoder&, int, const std::atomic<bool>*) {}
void Cluster::end() {}
const DistributedStats& Cluster::last_stats() const { return state_->stats; }

void Cluster::run(const Campaign&, const RunOptions& opt, const std::function<void(const RunOptions&)>& body) { body(opt); }

}  // namespace uamc
