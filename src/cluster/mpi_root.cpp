// Rank 0's side of a job of the MPI campaign engine (mpi_protocol.h; protocol: mpi_runner.h).
// One communication thread (the main thread: MPI_THREAD_FUNNELED) answers the serving
// ranks' requests from the queue of jobs and receives their records; the other threads take
// jobs from the same queue. Records, its own and received, go to the sink under one lock.
#include <omp.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>

#include "cluster/mpi_protocol.h"

namespace uamc::mpi {

DistributedStats run_root_job(const MpiComm& comm, const Campaign& c, const std::vector<std::int64_t>& indices, int threads,
                              const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink,
                              const std::atomic<bool>* cancel, const ScenarioChange& change) {
  const int size = comm.size();
  const auto& modify = change.apply;
  const double t_start = now_s();
  DistributedStats st;
  const std::string ctl = "J" + change.payload;
  for (int w = 1; w < size; ++w) comm.send(ctl.data(), ctl.size(), w, kCtl);

  std::mutex qmu, smu;  // queue and state / sink
  std::condition_variable cv;
  std::deque<Item> todo;
  for (const auto i : indices) todo.push_back({i, series_for && series_for(i)});
  bool stopping = false, workers_done = false;
  std::exception_ptr error;
  std::atomic<bool> stop_all{false};
  double root_trial_s = 0;  // guarded by qmu: rank 0's trial times, for the polling interval
  std::int64_t root_trials_timed = 0;
  std::vector<std::map<std::int64_t, bool>> outstanding(static_cast<std::size_t>(size));
  std::vector<int> worker_threads(static_cast<std::size_t>(size), 0);

  auto set_error = [&](std::exception_ptr e) {
    std::lock_guard<std::mutex> l(qmu);
    if (!error) error = e;
  };

#pragma omp parallel num_threads(threads + 1)
  {
    if (omp_get_thread_num() == 0) {
      // ---- communication thread (the main thread: MPI_THREAD_FUNNELED)
      try {
        int active = size - 1;
        std::vector<char> done(static_cast<std::size_t>(size), 0), stop_sent(static_cast<std::size_t>(size), 0);
        std::vector<char> buf;
        std::vector<std::int64_t> reply;
        Backoff bo;
        const int root_threads = omp_get_num_threads() - 1;
        const double cpu0 = thread_cpu_s();
        while (active > 0) {
          bool did = false;
          bool stop_now;
          {
            std::lock_guard<std::mutex> l(qmu);
            if (!stopping && ((cancel && cancel->load()) || error)) {
              stopping = true;
              stop_all.store(true);
              todo.clear();
              cv.notify_all();
            }
            stop_now = stopping;
            bo.follow_trials(root_trial_s, root_trials_timed);
          }
          if (stop_now)
            for (int w = 1; w < size; ++w)
              if (!done[w] && !stop_sent[w]) {
                comm.send(nullptr, 0, w, kStop);
                stop_sent[w] = 1;
              }
          MPI_Status ms;
          if (comm.probe(MPI_ANY_SOURCE, MPI_ANY_TAG, ms)) {
            did = true;
            const double t0 = now_s();
            comm.recv(ms, buf);
            const int w = ms.MPI_SOURCE;
            if (ms.MPI_TAG == kReq) {
              std::int32_t req[3] = {1, 1, 1};  // threads, idle, wanted
              if (buf.size() >= sizeof req) std::memcpy(req, buf.data(), sizeof req);
              worker_threads[w] = req[0];
              ++st.work_requests;
              st.work_bytes += static_cast<std::int64_t>(buf.size());
              reply.clear();
              {
                std::lock_guard<std::mutex> l(qmu);
                const auto R = static_cast<std::int64_t>(todo.size());
                if (stopping || R == 0) {
                  reply.push_back(kNoMore);
                } else {
                  std::int64_t total = std::max(root_threads, 0);
                  for (int r = 1; r < size; ++r) total += std::max(worker_threads[r], 1);
                  std::int64_t k;
                  if (R >= 2 * total) k = std::max<std::int64_t>(std::min<std::int64_t>(req[2], R / (2 * total)), std::max(req[1], 1));
                  else k = req[1];  // the tail: only for idle threads, no prefetch
                  k = std::min(k, R);
                  if (k <= 0) reply.push_back(kAskWhenIdle);
                  else {
                    reply.push_back(kItems);
                    for (std::int64_t j = 0; j < k; ++j) {
                      const Item it = todo.front();
                      todo.pop_front();
                      outstanding[w][it.index] = it.series;
                      reply.push_back(encode_item(it));
                    }
                  }
                }
              }
              comm.send(reply.data(), reply.size() * sizeof(std::int64_t), w, kWork);
              st.work_bytes += static_cast<std::int64_t>(reply.size() * sizeof(std::int64_t));
            } else if (ms.MPI_TAG == kRec) {
              TrialRecord rec;
              try {
                decode_record(buf, rec);
              } catch (...) {
                set_error(std::current_exception());
                continue;
              }
              outstanding[w].erase(rec.index);
              ++st.record_messages;
              st.record_bytes += static_cast<std::int64_t>(buf.size());
              if (!rec.series.empty()) {
                ++st.series_records;
                st.series_bytes += static_cast<std::int64_t>(buf.size());
              }
              const double t1 = now_s();
              st.root_recv_s += t1 - t0;
              bool ok;
              {
                std::lock_guard<std::mutex> l(qmu);
                ok = !error;
              }
              if (ok) {
                try {
                  std::lock_guard<std::mutex> l(smu);
                  sink(std::move(rec));
                  ++st.trials_workers;
                } catch (...) {
                  set_error(std::current_exception());
                }
              }
              st.root_sink_s += now_s() - t1;
            } else if (ms.MPI_TAG == kErr) {
              set_error(std::make_exception_ptr(std::runtime_error("rank " + std::to_string(w) + ": " + std::string(buf.begin(), buf.end()))));
            } else if (ms.MPI_TAG == kDone) {
              WorkerStats ws;
              if (buf.size() >= sizeof ws) std::memcpy(&ws, buf.data(), sizeof ws);
              add_worker_stats(st, ws);
              done[w] = 1;
              --active;
              {
                std::lock_guard<std::mutex> l(qmu);
                if (!stopping)  // a worker that left early (its own signal): others take its trials
                  for (auto it = outstanding[w].rbegin(); it != outstanding[w].rend(); ++it) todo.push_front({it->first, it->second});
                outstanding[w].clear();
                cv.notify_all();
              }
              comm.send(nullptr, 0, w, kFin);
            }
          }
          if (did) bo.reset();
          else bo.wait();
        }
        st.root_comm_cpu_s = thread_cpu_s() - cpu0;
      } catch (...) {
        set_error(std::current_exception());
        // Without the communication thread the job cannot go on: the MPI error handler
        // would have aborted for a communication failure, so this is a local one.
        std::fprintf(stderr, "uamc: fatal error in the MPI communication thread\n");
        MPI_Abort(MPI_COMM_WORLD, 1);
      }
      std::lock_guard<std::mutex> l(qmu);
      workers_done = true;
      cv.notify_all();
    } else {
      // ---- rank 0's compute threads: take trials straight from the queue
      TrialWorker worker(c);
      while (true) {
        Item it{};
        {
          std::unique_lock<std::mutex> l(qmu);
          cv.wait_for(l, std::chrono::milliseconds(50), [&] { return stopping || !todo.empty() || workers_done; });
          if (stopping || error) break;
          if (todo.empty()) {
            if (workers_done) break;
            continue;
          }
          it = todo.front();
          todo.pop_front();
        }
        try {
          TrialRecord rec;
          const double t0 = now_s();
          const bool ok = worker.run(it.index, it.series, modify, &stop_all, rec);
          {
            std::lock_guard<std::mutex> l(qmu);
            root_trial_s += now_s() - t0;
            ++root_trials_timed;
          }
          if (!ok) continue;
          std::lock_guard<std::mutex> l(smu);
          sink(std::move(rec));
          ++st.trials_root;
        } catch (...) {
          set_error(std::current_exception());
          std::lock_guard<std::mutex> l(qmu);
          cv.notify_all();
        }
      }
    }
  }
  // Fewer OpenMP threads than asked (e.g. OMP_THREAD_LIMIT) may leave trials handed back by
  // a worker: run them here.
  if (!error && !stopping && !todo.empty()) {
    std::vector<std::int64_t> rest;
    for (const auto& it : todo) rest.push_back(it.index);
    run_trials(c, rest, threads, series_for, sink, cancel, modify);
  }
  st.wall_s = now_s() - t_start;
  if (stats_requested()) print_stats(st, size);
  if (error) std::rethrow_exception(error);
  return st;
}

}  // namespace uamc::mpi
