// A serving rank's side of a job of the MPI campaign engine (mpi_protocol.h; protocol:
// mpi_runner.h). One communication thread (the main thread) asks rank 0 for work when the
// queue runs low, sends the records the compute threads produce (non-blocking) and passes
// STOP on; the compute threads take jobs from the queue.
#include <omp.h>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <utility>

#include "cluster/mpi_protocol.h"
#include "cluster/mpi_runner.h"

namespace uamc::mpi {

void run_worker_job(const MpiComm& comm, const DistributedJob& job, int threads, const std::atomic<bool>* cancel,
                    const std::string& decode_error) {
  std::mutex mu;
  std::condition_variable cv, comm_cv;  // to the compute threads, to the communication thread
  std::deque<Item> queue;
  int busy = 0;
  std::deque<std::vector<char>> outbox;
  std::vector<std::string> errors;
  if (!decode_error.empty()) errors.push_back(decode_error);
  bool exit_threads = false;
  std::atomic<bool> local_stop{false};
  double compute_s = 0;
  std::int64_t computed = 0;
  const int n_threads = job.campaign ? threads + 1 : 1;

#pragma omp parallel num_threads(n_threads)
  {
    if (omp_get_thread_num() == 0) {
      WorkerStats ws;
      const double cpu0 = thread_cpu_s();
      const int T = omp_get_num_threads() - 1;  // compute threads
      bool pending = false, no_more = false, stopped = false, done_sent = false, fin = false, deferred = false;
      double t_req = 0;
      std::vector<char> buf;
      std::deque<std::vector<char>> to_send;
      std::deque<std::pair<MPI_Request, std::vector<char>>> inflight;  // records being sent
      std::vector<std::string> errs;
      Backoff bo;
      auto stop_local = [&] {
        stopped = true;
        local_stop.store(true);
        std::lock_guard<std::mutex> l(mu);
        queue.clear();
        cv.notify_all();
      };
      while (!fin) {
        bool did = false;
        if (!stopped && cancel && cancel->load()) stop_local();
        MPI_Status ms;
        if (comm.probe(0, MPI_ANY_TAG, ms) && ms.MPI_TAG != kCtl) {
          did = true;
          comm.recv(ms, buf);
          if (ms.MPI_TAG == kWork) {
            pending = false;
            ws.wait_s += now_s() - t_req;
            std::int64_t status = kNoMore;
            if (buf.size() >= sizeof status) std::memcpy(&status, buf.data(), sizeof status);
            if (status == kNoMore) no_more = true;
            else if (status == kAskWhenIdle) deferred = true;
            else {
              deferred = false;
              if (!stopped) {
                std::lock_guard<std::mutex> l(mu);
                for (std::size_t k = 1; (k + 1) * sizeof(std::int64_t) <= buf.size(); ++k) {
                  std::int64_t v;
                  std::memcpy(&v, buf.data() + k * sizeof v, sizeof v);
                  queue.push_back(decode_item(v));
                }
                cv.notify_all();
              }
            }
          } else if (ms.MPI_TAG == kStop) {
            stop_local();
          } else if (ms.MPI_TAG == kFin) {
            fin = true;
          }
        }
        {
          std::lock_guard<std::mutex> l(mu);
          to_send.swap(outbox);
          errs.swap(errors);
          bo.follow_trials(compute_s, computed);
        }
        for (const auto& e : errs) {
          comm.send(e.data(), e.size(), 0, kErr);
          did = true;
          if (!stopped) stop_local();
        }
        errs.clear();
        // Records go out non-blocking: a large one (time series, beyond the eager limit) must
        // not make this thread spin in MPI_Send until rank 0 gets to it. MPI keeps the order.
        for (auto& r : to_send) {
          const double t0 = now_s();
          ws.records += 1;
          ws.record_bytes += static_cast<double>(r.size());
          inflight.emplace_back(MPI_REQUEST_NULL, std::move(r));
          inflight.back().first = comm.isend(inflight.back().second, 0, kRec);
          ws.send_s += now_s() - t0;
          did = true;
        }
        to_send.clear();
        while (!inflight.empty()) {
          int sent = 0;
          MPI_Test(&inflight.front().first, &sent, MPI_STATUS_IGNORE);
          if (!sent) break;
          inflight.pop_front();
        }
        if (!pending && !no_more && !stopped && !done_sent && T > 0) {
          int q, b;
          {
            std::lock_guard<std::mutex> l(mu);
            q = static_cast<int>(queue.size());
            b = busy;
          }
          const int idle = std::max(0, T - b - q);
          if (deferred ? idle > 0 : q < T) {
            const std::int32_t req[3] = {T, idle, std::max(1, 2 * T - b - q)};
            comm.send(req, sizeof req, 0, kReq);
            pending = true;
            t_req = now_s();
            ws.requests += 1;
            did = true;
          }
        }
        if (!done_sent && !pending && (no_more || stopped || T <= 0)) {
          bool ready;
          {
            std::lock_guard<std::mutex> l(mu);
            ready = (queue.empty() || stopped || T <= 0) && busy == 0 && outbox.empty() && errors.empty();
            if (ready) {
              exit_threads = true;
              cv.notify_all();
            }
          }
          if (ready) {
            {
              std::lock_guard<std::mutex> l(mu);
              ws.compute_s = compute_s;
            }
            ws.comm_cpu_s = thread_cpu_s() - cpu0;
            comm.send(&ws, sizeof ws, 0, kDone);
            done_sent = true;
            did = true;
          }
        }
        if (did) {
          bo.reset();
        } else if (!pending && !done_sent && inflight.empty()) {
          // Nothing in flight with rank 0: sleep until a compute thread has news (a record, a
          // free slot, the end of its work), at most 10 ms (how late STOP or this rank's own
          // signal may be seen). Keeps the communication thread's CPU near zero.
          std::unique_lock<std::mutex> l(mu);
          comm_cv.wait_for(l, std::chrono::milliseconds(10), [&] {
            const int q = static_cast<int>(queue.size());
            const int idle = std::max(0, T - busy - q);
            const bool want = !no_more && !stopped && T > 0 && (deferred ? idle > 0 : q < T);
            const bool finish = (no_more || stopped || T <= 0) && busy == 0;
            return !outbox.empty() || !errors.empty() || want || finish;
          });
        } else {
          bo.wait();
        }
      }
      // Rank 0 has received every record before it sent FIN: these complete at once.
      for (auto& r : inflight) MPI_Wait(&r.first, MPI_STATUS_IGNORE);
    } else {
      TrialWorker worker(*job.campaign);
      while (true) {
        Item it{};
        {
          std::unique_lock<std::mutex> l(mu);
          cv.wait_for(l, std::chrono::milliseconds(50), [&] { return exit_threads || !queue.empty(); });
          if (exit_threads) break;
          if (queue.empty()) continue;
          it = queue.front();
          queue.pop_front();
          ++busy;
        }
        comm_cv.notify_one();  // a free slot in the queue: the communication thread may ask for more
        std::vector<char> bytes;
        std::string err;
        const double t0 = now_s();
        try {
          TrialRecord rec;
          if (worker.run(it.index, it.series, job.modify, &local_stop, rec)) bytes = encode_record(rec);
        } catch (const std::exception& e) {
          err = e.what();
        } catch (...) {
          err = "unknown error";
        }
        std::lock_guard<std::mutex> l(mu);
        compute_s += now_s() - t0;
        ++computed;
        --busy;
        if (!bytes.empty()) outbox.push_back(std::move(bytes));
        if (!err.empty()) errors.push_back(err);
        comm_cv.notify_one();
      }
    }
  }
}

}  // namespace uamc::mpi
