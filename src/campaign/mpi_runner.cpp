// The MPI campaign engine; compiled only with -DUAMC_WITH_MPI=ON. Protocol: mpi_runner.h.
#include "campaign/mpi_runner.h"

#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>

namespace uamc {

namespace {

MPI_Comm g_comm = MPI_COMM_NULL;
bool g_ended = false;
DistributedStats g_stats;

enum Tag : int { kCtl = 101, kReq, kWork, kStop, kFin, kRec, kErr, kDone };
enum WorkStatus : std::int64_t { kItems = 0, kNoMore = 1, kAskWhenIdle = 2 };

MPI_Comm comm() { return g_comm != MPI_COMM_NULL ? g_comm : MPI_COMM_WORLD; }

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// CPU time of the calling thread (what the communication threads take from the compute).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Polling without spinning: the communication threads sleep from 20 us up to a maximum
/// when idle (a blocking MPI receive would busy-wait a core in OpenMPI). Each wake-up costs
/// some microseconds of CPU in MPI's progress engine, so the maximum follows the trials'
/// length (1/100 of a mean trial, 0.2 to 5 ms): prefetching hides that latency, and the
/// communication threads stay well below 1% of a core.
class Backoff {
 public:
  explicit Backoff(long max_us = 500) : max_us_(max_us) {}
  void reset() { us_ = 20; }
  void wait() {
    timespec ts{0, us_ * 1000L};
    nanosleep(&ts, nullptr);
    us_ = std::min(us_ * 2, max_us_);
  }
  /// Sets the maximum from the mean trial time so far (s).
  void follow_trials(double total_s, std::int64_t n) {
    if (n > 0) max_us_ = std::clamp(static_cast<long>(1e6 * total_s / static_cast<double>(n) / 100.0), 200L, 5000L);
  }

 private:
  long us_ = 20, max_us_;
};

void send_bytes(const void* data, std::size_t n, int dest, int tag) {
  MPI_Send(const_cast<void*>(data), static_cast<int>(n), MPI_BYTE, dest, tag, comm());
}

/// Receives the probed message into `buf` (its size: the message's).
void recv_probed(const MPI_Status& st, std::vector<char>& buf) {
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  buf.resize(static_cast<std::size_t>(n));
  MPI_Recv(buf.empty() ? nullptr : buf.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, comm(), MPI_STATUS_IGNORE);
}

// ---- record serialization (same binary on every rank: native layout)

struct RecordHeader {
  std::int64_t index;
  std::int32_t outcome;
  std::uint32_t reason_len;
  double failure_time;
  std::uint32_t n_params, n_metrics, n_series, reserved;
};

std::vector<char> encode_record(const TrialRecord& r) {
  RecordHeader h{r.index,
                 static_cast<std::int32_t>(r.result.outcome.code),
                 static_cast<std::uint32_t>(r.result.outcome.reason.size()),
                 r.result.outcome.time,
                 static_cast<std::uint32_t>(r.params.size()),
                 static_cast<std::uint32_t>(r.result.metrics.values.size()),
                 static_cast<std::uint32_t>(r.series.size()),
                 0};
  const std::size_t nd = r.params.size() + r.result.metrics.values.size() + r.series.size();
  std::vector<char> b(sizeof h + nd * sizeof(double) + h.reason_len);
  char* p = b.data();
  std::memcpy(p, &h, sizeof h);
  p += sizeof h;
  auto put = [&](const double* d, std::size_t n) {
    if (n) std::memcpy(p, d, n * sizeof(double));
    p += n * sizeof(double);
  };
  put(r.params.data(), r.params.size());
  put(r.result.metrics.values.data(), r.result.metrics.values.size());
  put(r.series.data(), r.series.size());
  if (h.reason_len) std::memcpy(p, r.result.outcome.reason.data(), h.reason_len);
  return b;
}

void decode_record(const std::vector<char>& b, TrialRecord& r) {
  RecordHeader h{};
  if (b.size() < sizeof h) throw std::runtime_error("MPI: truncated trial record");
  std::memcpy(&h, b.data(), sizeof h);
  const std::size_t nd = std::size_t{h.n_params} + h.n_metrics + h.n_series;
  if (b.size() != sizeof h + nd * sizeof(double) + h.reason_len || h.n_metrics != r.result.metrics.values.size())
    throw std::runtime_error("MPI: malformed trial record (ranks running different uamc builds?)");
  const char* p = b.data() + sizeof h;
  r.index = h.index;
  r.result.outcome.code = static_cast<Outcome>(h.outcome);
  r.result.outcome.time = h.failure_time;
  r.result.cancelled = false;
  auto get = [&](double* d, std::size_t n) {
    if (n) std::memcpy(d, p, n * sizeof(double));
    p += n * sizeof(double);
  };
  r.params.resize(h.n_params);
  get(r.params.data(), h.n_params);
  get(r.result.metrics.values.data(), h.n_metrics);
  r.series.resize(h.n_series);
  get(r.series.data(), h.n_series);
  r.result.outcome.reason.assign(p, h.reason_len);
}

struct Item {
  std::int64_t index;
  bool series;
};

// Worker statistics sent with DONE.
struct WorkerStats {
  double records = 0, record_bytes = 0, send_s = 0, wait_s = 0, requests = 0, work_bytes = 0, compute_s = 0, comm_cpu_s = 0;
};

void print_stats(const DistributedStats& s, int size) {
  const double nrec = std::max<double>(1.0, static_cast<double>(s.record_messages));
  const double nplain = std::max<double>(1.0, static_cast<double>(s.record_messages - s.series_records));
  std::fprintf(stderr,
               "mpi: %d ranks: %lld trials (%lld on rank 0, %lld on the others) in %.3f s\n"
               "mpi:   record messages %lld: %.0f B each without series, %.0f B with (%lld); MPI_Isend %.1f us/record\n"
               "mpi:   work requests %lld (%.2f per distributed trial, %.0f B each way on average), round trip %.1f us\n"
               "mpi:   rank 0 per received record: receive+decode %.1f us, sink %.1f us\n"
               "mpi:   CPU of the communication threads: %.2f ms per distributed trial on the workers, %.2f ms on rank 0;"
               " worker compute %.2f ms per trial (communication %.3f%% of it)\n",
               size, static_cast<long long>(s.trials_root + s.trials_workers), static_cast<long long>(s.trials_root),
               static_cast<long long>(s.trials_workers), s.wall_s, static_cast<long long>(s.record_messages),
               static_cast<double>(s.record_bytes - s.series_bytes) / nplain,
               s.series_records ? static_cast<double>(s.series_bytes) / static_cast<double>(s.series_records) : 0.0,
               static_cast<long long>(s.series_records), 1e6 * s.worker_send_s / nrec, static_cast<long long>(s.work_requests),
               static_cast<double>(s.work_requests) / nrec,
               static_cast<double>(s.work_bytes) / std::max(1.0, 2.0 * static_cast<double>(s.work_requests)),
               1e6 * s.worker_wait_s / std::max(1.0, static_cast<double>(s.work_requests)), 1e6 * s.root_recv_s / nrec,
               1e6 * s.root_sink_s / nrec, 1e3 * s.worker_comm_cpu_s / nrec, 1e3 * s.root_comm_cpu_s / nrec,
               1e3 * s.worker_compute_s / nrec, s.worker_compute_s > 0 ? 100.0 * s.worker_comm_cpu_s / s.worker_compute_s : 0.0);
}

// ---------------------------------------------------------------------------------------
// Rank 0

void root_job(const Campaign& c, const std::vector<std::int64_t>& indices, int threads,
              const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink,
              const std::atomic<bool>* cancel, const std::function<void(Scenario&)>& modify, const std::string& job) {
  if (g_ended) throw std::logic_error("run_trials_distributed after end_distributed");
  const int size = mpi_size();
  const double t_start = now_s();
  DistributedStats st;
  const std::string ctl = "J" + job;
  for (int w = 1; w < size; ++w) send_bytes(ctl.data(), ctl.size(), w, kCtl);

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
                send_bytes(nullptr, 0, w, kStop);
                stop_sent[w] = 1;
              }
          int flag = 0;
          MPI_Status ms;
          MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm(), &flag, &ms);
          if (flag) {
            did = true;
            const double t0 = now_s();
            recv_probed(ms, buf);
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
                      reply.push_back(it.index * 2 + (it.series ? 1 : 0));
                    }
                  }
                }
              }
              send_bytes(reply.data(), reply.size() * sizeof(std::int64_t), w, kWork);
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
              st.worker_send_s += ws.send_s;
              st.worker_wait_s += ws.wait_s;
              st.worker_compute_s += ws.compute_s;
              st.worker_comm_cpu_s += ws.comm_cpu_s;
              done[w] = 1;
              --active;
              {
                std::lock_guard<std::mutex> l(qmu);
                if (!stopping)  // a worker that left early (its own signal): others take its trials
                  for (auto it = outstanding[w].rbegin(); it != outstanding[w].rend(); ++it) todo.push_front({it->first, it->second});
                outstanding[w].clear();
                cv.notify_all();
              }
              send_bytes(nullptr, 0, w, kFin);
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
  g_stats = st;
  if (const char* e = std::getenv("UAMC_MPI_STATS"); e && *e && *e != '0') print_stats(st, size);
  if (error) std::rethrow_exception(error);
}

// ---------------------------------------------------------------------------------------
// Ranks > 0

void worker_job(const DistributedJob& job, int threads, const std::atomic<bool>* cancel, const std::string& decode_error) {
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
        int flag = 0;
        MPI_Status ms;
        MPI_Iprobe(0, MPI_ANY_TAG, comm(), &flag, &ms);
        if (flag && ms.MPI_TAG != kCtl) {
          did = true;
          recv_probed(ms, buf);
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
                  queue.push_back({v >> 1, (v & 1) != 0});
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
          send_bytes(e.data(), e.size(), 0, kErr);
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
          MPI_Isend(inflight.back().second.data(), static_cast<int>(inflight.back().second.size()), MPI_BYTE, 0, kRec, comm(),
                    &inflight.back().first);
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
            send_bytes(req, sizeof req, 0, kReq);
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
            send_bytes(&ws, sizeof ws, 0, kDone);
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

}  // namespace

// ---------------------------------------------------------------------------------------

MpiEnvironment::MpiEnvironment(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    std::fprintf(stderr, "uamc: the MPI library does not provide MPI_THREAD_FUNNELED\n");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Comm_dup(MPI_COMM_WORLD, &g_comm);
}

MpiEnvironment::~MpiEnvironment() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  if (g_comm != MPI_COMM_NULL) MPI_Comm_free(&g_comm);
  MPI_Finalize();
}

int mpi_rank() {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (!init || fin) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int mpi_size() {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (!init || fin) return 1;
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

void run_trials_distributed(const Campaign& c, const std::vector<std::int64_t>& indices, int threads,
                            const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink,
                            const std::atomic<bool>* cancel, const std::function<void(Scenario&)>& modify,
                            const std::string& job) {
  if (mpi_size() <= 1) {
    run_trials(c, indices, threads, series_for, sink, cancel, modify);
    return;
  }
  if (mpi_rank() != 0) throw std::logic_error("run_trials_distributed is called on rank 0 (the other ranks serve)");
  if (threads <= 0) threads = omp_get_max_threads();
  root_job(c, indices, threads, series_for, sink, cancel, modify, job);
}

void serve_distributed(const JobDecoder& decode, int threads, const std::atomic<bool>* cancel) {
  if (mpi_size() <= 1 || mpi_rank() == 0) return;
  if (threads <= 0) threads = omp_get_max_threads();
  Backoff bo(1000);
  std::vector<char> buf;
  while (true) {
    int flag = 0;
    MPI_Status ms;
    MPI_Iprobe(0, kCtl, comm(), &flag, &ms);
    if (!flag) {
      bo.wait();
      continue;
    }
    bo.reset();
    recv_probed(ms, buf);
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
    worker_job(job, threads, cancel, err);
  }
}

void end_distributed() {
  if (g_ended || mpi_size() <= 1 || mpi_rank() != 0) return;
  g_ended = true;
  const char e = 'E';
  for (int w = 1; w < mpi_size(); ++w) send_bytes(&e, 1, w, kCtl);
}

const DistributedStats& last_distributed_stats() { return g_stats; }

void run_distributed(const Campaign& c, const RunOptions& opt, const std::function<void(const RunOptions&)>& body) {
  if (mpi_size() <= 1) {
    body(opt);
    return;
  }
  if (mpi_rank() != 0) {
    serve_distributed([&](const std::string&) { return DistributedJob{&c, {}}; }, opt.threads, opt.cancel);
    return;
  }
  struct End {
    ~End() {
      try {
        end_distributed();
      } catch (...) {
      }
    }
  } end;
  RunOptions o = opt;
  o.ranks = mpi_size();
  o.executor = [](const Campaign& cc, const std::vector<std::int64_t>& idx, int threads,
                  const std::function<bool(std::int64_t)>& series_for, const RecordSink& sink, const std::atomic<bool>* cancel) {
    run_trials_distributed(cc, idx, threads, series_for, sink, cancel);
  };
  body(o);
}

RunSummary run_campaign_distributed(const Campaign& c, const RunOptions& opt) {
  RunSummary s;
  run_distributed(c, opt, [&](const RunOptions& o) { s = run_campaign(c, o); });
  return s;
}

void agree_or_throw(std::exception_ptr local_error) {
  const int size = mpi_size();
  if (size <= 1) {
    if (local_error) std::rethrow_exception(local_error);
    return;
  }
  int mine = local_error ? 1 : 0;
  std::vector<int> all(static_cast<std::size_t>(size), 0);
  MPI_Allgather(&mine, 1, MPI_INT, all.data(), 1, MPI_INT, comm());
  const auto first = std::find(all.begin(), all.end(), 1);
  if (first == all.end()) return;
  if (first - all.begin() == mpi_rank()) std::rethrow_exception(local_error);
  throw SilentExit(2);
}

}  // namespace uamc
