// Crash tolerance: a child process writes a table and is killed with SIGKILL at chosen
// moments; the parent reopens the file and checks what the design promises.
//
// Determinism: the child writes one byte to a pipe after each committed batch (after
// write_rows / append returned), the parent kills after receiving k of them plus a delay.
// The properties checked hold wherever the kill lands; k and the delays only vary where.
#include <hdf5.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>

#include "storage/append_table.h"
#include "storage/h5file.h"
#include "storage/row_array.h"
#include "storage/trial_table.h"
#include "storage_test_util.h"

using namespace uamc::storage;
using uamc::storage::test::same_bits;
using uamc::storage::test::temp_file;

namespace {

constexpr std::int64_t kRows = 3000;
constexpr std::int64_t kBatch = 60;
constexpr std::int32_t kNotRun = 8;

TrialTableSpec crash_spec() {
  TrialTableSpec s;
  s.n_rows = kRows;
  for (int c = 0; c < 6; ++c) s.params.push_back({std::string("p").append(std::to_string(c)), {"1", ""}});
  for (int c = 0; c < 8; ++c) s.metrics.push_back({std::string("m").append(std::to_string(c)), {"1", ""}});
  s.outcome_names = {"success", "a", "b", "c", "d", "e", "f", "g", "not_run"};
  s.not_run_outcome = kNotRun;
  return s;
}

constexpr std::int64_t kEvery = 10;     // every 10th trial has a down-sampled series row
constexpr std::uint64_t kSamples = 64;

std::vector<double> series_row(std::int64_t i) {
  std::vector<double> v(kSamples * 3);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = std::cos(static_cast<double>(i) + 0.01 * static_cast<double>(k));
  return v;
}

TrialRow crash_row(std::int64_t i) {
  TrialRow r;
  r.index = i;
  r.outcome = static_cast<std::int32_t>(i % 8);
  r.failure_time = 0.5 + static_cast<double>(i);
  for (int c = 0; c < 6; ++c) r.params.push_back(std::sin(static_cast<double>(i * 10 + c)));
  for (int c = 0; c < 8; ++c) r.metrics.push_back(static_cast<double>(i) * 1000.0 + c);
  return r;
}

// The order in which the child writes trials: shuffled, as from parallel workers.
std::vector<std::int64_t> write_order() {
  std::vector<std::int64_t> order(kRows);
  std::iota(order.begin(), order.end(), std::int64_t{0});
  std::mt19937_64 rng(2024);
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

void send(int fd, char c) {
  while (::write(fd, &c, 1) != 1) {
  }
}

/// Forks a child running `body(write_fd)`; returns its pid and the read end of the pipe.
template <class Body>
std::pair<pid_t, int> spawn(Body body) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    int rc = 0;
    try {
      body(fds[1]);
      send(fds[1], 'd');
      for (;;) ::pause();  // wait for the kill
    } catch (...) {
      rc = 3;
    }
    ::_exit(rc);
  }
  ::close(fds[1]);
  return {pid, fds[0]};
}

/// Reads markers until the `k`-th start marker ('w', sent just before a batch is written)
/// arrived or the child finished ('d'); returns the number of commit markers ('b', sent
/// after a batch was written) received. Fails the test if the child dies or stalls.
int wait_markers(int fd, int k) {
  int starts = 0, commits = 0;
  while (starts < k) {
    pollfd p{fd, POLLIN, 0};
    REQUIRE(::poll(&p, 1, 60000) == 1);
    char c = 0;
    REQUIRE(::read(fd, &c, 1) == 1);  // 0 = the child died before the kill
    if (c == 'd') break;
    if (c == 'w') ++starts;
    if (c == 'b') ++commits;
  }
  return commits;
}

void kill_child(pid_t pid, int fd, int delay_us) {
  if (delay_us > 0) ::usleep(static_cast<useconds_t>(delay_us));
  REQUIRE(::kill(pid, SIGKILL) == 0);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  ::close(fd);
  REQUIRE(WIFSIGNALED(status));  // killed by us, not exited with an error
  REQUIRE(WTERMSIG(status) == SIGKILL);
}

struct KillPlan {
  int start;     // kill after the child announced this many batch starts ...
  int delay_us;  // ... plus this delay
};

// Delays from 0 to a few batch durations, so that kills land before, inside and after the
// data writes, the flushes and the status write of a batch; plus one kill at creation's end
// (start 0) and one after the child finished.
std::vector<KillPlan> kill_plans() {
  std::vector<KillPlan> plans = {{0, 0}, {1000, 0}};
  for (int j = 0; j < 24; ++j) plans.push_back({1 + (j * 7) % 40, j * 20});
  plans.push_back({3, 1500});
  plans.push_back({9, 4000});
  return plans;
}

}  // namespace

TEST_CASE("After SIGKILL at any moment every trial row with status 1 is complete and the file accepts more rows",
          "[storage][crash]") {
  const auto order = write_order();
  for (const auto& plan : kill_plans()) {
    const std::string path = temp_file("crash_trials_" + std::to_string(plan.start) + "_" + std::to_string(plan.delay_us));
    auto [pid, fd] = spawn([&](int wfd) {
      H5File f = H5File::create(path, true);
      TrialTable t = TrialTable::create(f, "/trials", crash_spec());
      RowArray series = RowArray::create(f, "/timeseries/p", kRows / kEvery, {kSamples, 3}, {"m", "p", "W", "x,y,z"});
      f.flush();
      send(wfd, 'c');
      for (std::int64_t b = 0; b < kRows / kBatch; ++b) {
        std::vector<TrialRow> rows;
        for (std::int64_t k = 0; k < kBatch; ++k) rows.push_back(crash_row(order[static_cast<std::size_t>(b * kBatch + k)]));
        send(wfd, 'w');
        // As the campaign does: series rows of the batch's recorded trials, then the rows.
        for (const auto& r : rows)
          if (r.index % kEvery == 0) series.write_row(static_cast<std::uint64_t>(r.index / kEvery), series_row(r.index).data());
        t.write_rows(rows);
        send(wfd, 'b');
        ::usleep(200);
      }
    });
    // Wait for the creation marker first: a kill during create is outside the guarantee.
    {
      pollfd p{fd, POLLIN, 0};
      REQUIRE(::poll(&p, 1, 60000) == 1);
      char c = 0;
      REQUIRE(::read(fd, &c, 1) == 1);
      REQUIRE(c == 'c');
    }
    const int committed = wait_markers(fd, plan.start);
    kill_child(pid, fd, plan.delay_us);
    INFO("kill after " << committed << " committed batches + " << plan.delay_us << " us");

    {
      H5File f = H5File::open_rw(path);
      TrialTable t = TrialTable::open(f, "/trials");
      REQUIRE(t.n_rows() == kRows);
      const auto status = t.status();
      std::vector<std::vector<double>> p, m;
      for (const auto& n : t.param_names()) p.push_back(t.read_param(n));
      for (const auto& n : t.metric_names()) m.push_back(t.read_metric(n));
      const auto outcome = t.read_outcome();
      const auto ft = t.read_failure_time();
      std::int64_t done = 0, bad = 0;
      std::vector<TrialRow> rest;
      for (std::int64_t i = 0; i < kRows; ++i) {
        const auto u = static_cast<std::size_t>(i);
        REQUIRE((status[u] == 0 || status[u] == 1));
        if (status[u] == 0) {
          rest.push_back(crash_row(i));
          continue;
        }
        ++done;
        const TrialRow e = crash_row(i);
        bool ok = outcome[u] == e.outcome && same_bits(ft[u], e.failure_time);
        for (std::size_t c = 0; c < p.size(); ++c) ok = ok && same_bits(p[c][u], e.params[c]);
        for (std::size_t c = 0; c < m.size(); ++c) ok = ok && same_bits(m[c][u], e.metrics[c]);
        if (!ok) ++bad;
      }
      REQUIRE(bad == 0);
      REQUIRE(done >= committed * kBatch);  // nothing acknowledged is lost
      // The series row of every done recorded trial is complete too (written before the
      // data flush that precedes the status).
      RowArray series = RowArray::open(f, "/timeseries/p");
      std::int64_t bad_series = 0;
      for (std::int64_t i = 0; i < kRows; i += kEvery)
        if (status[static_cast<std::size_t>(i)] == 1) {
          const auto got = series.read_row(static_cast<std::uint64_t>(i / kEvery));
          const auto want = series_row(i);
          for (std::size_t k = 0; k < got.size(); ++k)
            if (!same_bits(got[k], want[k])) ++bad_series;
        }
      REQUIRE(bad_series == 0);
      // Resume: the missing rows, and more structure, go into the same file.
      t.write_rows(rest);
      f.write_string("/after_crash", "resumed");
      f.set_attr("/", "complete", std::int8_t{1});
    }
    H5File f = H5File::open_ro(path);
    TrialTable t = TrialTable::open(f, "/trials");
    REQUIRE(t.n_done() == kRows);
    for (std::int64_t i = 0; i < kRows; i += 101) REQUIRE(t.read_row(i).metrics == crash_row(i).metrics);
    REQUIRE(f.read_string("/after_crash") == "resumed");
    REQUIRE(f.get_attr_int64("/", "complete") == 1);
    std::string out;
    REQUIRE(uamc::storage::test::h5dump_header(path, out) == 0);
  }
}

TEST_CASE("After SIGKILL during appends the AppendTable reopens with every acknowledged row intact",
          "[storage][crash]") {
  const std::vector<AppendColumn> cols = {{"index", ColumnType::int64, {}},
                                          {"gains/a", ColumnType::float64, {}},
                                          {"gains/b", ColumnType::float64, {}},
                                          {"objective", ColumnType::float64, {}}};
  auto value = [](std::int64_t i, int c) { return std::cos(static_cast<double>(i)) + c; };
  for (const auto& plan : kill_plans()) {
    const std::string path = temp_file("crash_append_" + std::to_string(plan.start) + "_" + std::to_string(plan.delay_us));
    auto [pid, fd] = spawn([&](int wfd) {
      H5File f = H5File::create(path, true);
      AppendTable t = AppendTable::create(f, "/evaluations", cols, 16);
      send(wfd, 'c');
      for (std::int64_t i = 0; i < 400; ++i) {
        send(wfd, 'w');
        t.append({value(i, 0), value(i, 1), value(i, 2)}, {i});
        send(wfd, 'b');
        ::usleep(100);
      }
    });
    {
      pollfd p{fd, POLLIN, 0};
      REQUIRE(::poll(&p, 1, 60000) == 1);
      char c = 0;
      REQUIRE(::read(fd, &c, 1) == 1);
      REQUIRE(c == 'c');
    }
    const int committed = wait_markers(fd, plan.start);
    kill_child(pid, fd, plan.delay_us);
    INFO("kill after " << committed << " appends + " << plan.delay_us << " us");
    std::int64_t rows = 0;
    {
      H5File f = H5File::open_rw(path);
      AppendTable t = AppendTable::open(f, "/evaluations", cols);
      rows = t.rows();
      REQUIRE(rows >= committed);
      const auto idx = t.read_int("index");
      const auto a = t.read_float("gains/a"), b = t.read_float("gains/b"), o = t.read_float("objective");
      for (std::int64_t i = 0; i < rows; ++i) {
        const auto u = static_cast<std::size_t>(i);
        REQUIRE(idx[u] == i);
        REQUIRE(same_bits(a[u], value(i, 0)));
        REQUIRE(same_bits(b[u], value(i, 1)));
        REQUIRE(same_bits(o[u], value(i, 2)));
      }
      for (std::int64_t i = rows; i < rows + 20; ++i) t.append({value(i, 0), value(i, 1), value(i, 2)}, {i});
    }
    H5File f = H5File::open_ro(path);
    AppendTable t = AppendTable::open(f, "/evaluations");
    REQUIRE(t.rows() == rows + 20);
    REQUIRE(t.read_int("index").back() == rows + 19);
    REQUIRE(same_bits(t.read_float("objective").back(), value(rows + 19, 2)));
  }
}

// The state the flake above (1 run in ~70 under load) left, made deterministic: HDF5 writes
// the superblock, which holds the end-of-allocation (EOA), last in a flush, so a kill inside
// the flush of an append that allocated a chunk leaves the chunk and the metadata pointing at
// it on disk, past the EOA of the old superblock. Here the file after the append is copied
// and its superblock replaced by the one from before the append (the only other difference a
// superblock of this format could hold, the root group's address, does not change).
TEST_CASE("A file whose last flush was cut before the superblock's end of allocation reopens for appends with its rows intact",
          "[storage][crash]") {
  const std::vector<AppendColumn> cols = {{"index", ColumnType::int64, {}}, {"objective", ColumnType::float64, {}}};
  const std::string path = temp_file("eoa_cut_live"), cut = temp_file("eoa_cut");
  std::vector<char> old_superblock;
  {
    H5File f = H5File::create(path, true);
    AppendTable t = AppendTable::create(f, "/evaluations", cols, 16);
    H5F_info2_t info;
    REQUIRE(H5Fget_info2(static_cast<hid_t>(f.native_id()), &info) >= 0);
    REQUIRE(info.super.super_size > 0);
    old_superblock.resize(static_cast<std::size_t>(info.super.super_size));
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in.read(old_superblock.data(), static_cast<std::streamsize>(old_superblock.size())));
    t.append({0.5}, {0});  // allocates the first chunk of each column, flushes
    std::filesystem::copy_file(path, cut, std::filesystem::copy_options::overwrite_existing);
  }
  {
    std::fstream io(cut, std::ios::binary | std::ios::in | std::ios::out);
    io.write(old_superblock.data(), static_cast<std::streamsize>(old_superblock.size()));
    REQUIRE(io);
  }
  {  // the state of the flake: the stored EOA ends before data the metadata refers to
    const hid_t id = H5Fopen(cut.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(id >= 0);
    haddr_t eoa = 0;
    REQUIRE(H5Fget_eoa(id, &eoa) >= 0);
    H5Fclose(id);
    REQUIRE(eoa < std::filesystem::file_size(cut));
  }
  {
    H5File f = H5File::open_rw(cut);
    AppendTable t = AppendTable::open(f, "/evaluations", cols);
    REQUIRE(t.rows() == 1);
    REQUIRE(t.read_int("index") == std::vector<std::int64_t>{0});
    for (std::int64_t i = 1; i < 40; ++i) t.append({0.5 + static_cast<double>(i)}, {i});  // rewrites chunk 0, adds chunks
  }
  H5File f = H5File::open_ro(cut);
  AppendTable t = AppendTable::open(f, "/evaluations");
  REQUIRE(t.rows() == 40);
  const auto idx = t.read_int("index");
  const auto obj = t.read_float("objective");
  for (std::int64_t i = 0; i < 40; ++i) {
    REQUIRE(idx[static_cast<std::size_t>(i)] == i);
    REQUIRE(same_bits(obj[static_cast<std::size_t>(i)], 0.5 + static_cast<double>(i)));
  }
  std::string out;
  REQUIRE(uamc::storage::test::h5dump_header(cut, out) == 0);
}
