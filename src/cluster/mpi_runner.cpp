// Cluster with MPI (mpi_runner.h; compiled only with -DUAMC_WITH_MPI=ON): MPI's lifetime,
// the engine's communicator, the jobs' control messages (CTL "J"/"E") and the executor that
// runs a job's two sides (mpi_protocol.h).
#include <omp.h>

#include <algorithm>
#include <cstdio>

#include "cluster/mpi_comm.h"
#include "cluster/mpi_protocol.h"
#include "cluster/mpi_runner.h"

namespace uamc {

namespace {

/// MPI_Init_thread(MPI_THREAD_FUNNELED), before the communicator is duplicated.
bool init_mpi(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    std::fprintf(stderr, "uamc: the MPI library does not provide MPI_THREAD_FUNNELED\n");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  return true;
}

}  // namespace

struct Cluster::State {
  State(int& argc, char**& argv) : initialised(init_mpi(argc, argv)) {}
  bool initialised;
  mpi::MpiComm comm;       // duplicated after MPI_Init_thread (member order), freed before MPI_Finalize
  bool ended = false;      // end() was called: the serving ranks are gone
  DistributedStats stats;  // of the last job
};

Cluster::Cluster(int& argc, char**& argv) : state_(std::make_unique<State>(argc, argv)) {}

Cluster::~Cluster() {
  state_.reset();  // frees the communicator
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

int Cluster::rank() const { return state_->comm.rank(); }
int Cluster::size() const { return state_->comm.size(); }

void Cluster::agree_or_throw(std::exception_ptr local_error) const {
  if (size() <= 1) {
    if (local_error) std::rethrow_exception(local_error);
    return;
  }
  const std::vector<int> all = state_->comm.allgather(local_error ? 1 : 0);
  const auto first = std::find(all.begin(), all.end(), 1);
  if (first == all.end()) return;
  if (first - all.begin() == rank()) std::rethrow_exception(local_error);
  throw SilentExit(2);
}

TrialExecutor Cluster::executor() {
  if (size() <= 1) return {};
  if (rank() != 0) throw std::logic_error("Cluster::executor is for rank 0 (the other ranks serve)");
  return [this](const Campaign& c, const std::vector<std::int64_t>& indices, int threads,
                const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink, const std::atomic<bool>* cancel,
                const ScenarioChange& change) {
    if (state_->ended) throw std::logic_error("a distributed job after Cluster::end");
    if (threads <= 0) threads = omp_get_max_threads();
    state_->stats = DistributedStats{};
    state_->stats = mpi::run_root_job(state_->comm, c, indices, threads, series_for, sink, cancel, change);
  };
}

void Cluster::serve(const JobDecoder& decode, int threads, const std::atomic<bool>* cancel) {
  if (size() <= 1 || rank() == 0) return;
  if (threads <= 0) threads = omp_get_max_threads();
  const mpi::MpiComm& comm = state_->comm;
  mpi::Backoff bo(1000);
  std::vector<char> buf;
  while (true) {
    MPI_Status ms;
    if (!comm.probe(0, mpi::kCtl, ms)) {
      bo.wait();
      continue;
    }
    bo.reset();
    comm.recv(ms, buf);
    if (buf.empty() || buf[0] == 'E') return;
    DistributedJob job;
    std::string err;
    try {
      job = decode(std::string(buf.begin() + 1, buf.end()));
      if (!job.campaign) err = "no campaign for this job";
    } catch (const std::exception& e) {
      err = e.what();
    }
    if (!err.empty()) job = DistributedJob{};
    mpi::run_worker_job(comm, job, threads, cancel, err);
  }
}

void Cluster::end() {
  if (state_->ended || size() <= 1 || rank() != 0) return;
  state_->ended = true;
  const char e = 'E';
  for (int w = 1; w < size(); ++w) state_->comm.send(&e, 1, w, mpi::kCtl);
}

const DistributedStats& Cluster::last_stats() const { return state_->stats; }

void Cluster::run(const Campaign& c, const RunOptions& opt, const std::function<void(const RunOptions&)>& body) {
  if (size() <= 1) {
    body(opt);
    return;
  }
  if (rank() != 0) {
    serve([&](const std::string&) { return DistributedJob{&c, {}}; }, opt.threads, opt.cancel);
    return;
  }
  struct End {  // releases the serving ranks however body leaves
    Cluster& cluster;
    ~End() {
      try {
        cluster.end();
      } catch (...) {
      }
    }
  } end{*this};
  RunOptions o = opt;
  o.ranks = size();
  o.executor = executor();
  body(o);
}

}  // namespace uamc
