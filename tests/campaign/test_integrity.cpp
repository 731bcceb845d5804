// Guarantees against lost or mixed records (issue 11): a resume or a merge never mixes
// records computed with other settings, and names what differs.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cluster/merge.h"
#include "campaign/runner.h"
#include "campaign_fixture.h"

using namespace uamc;
using namespace uamc::testing;
namespace fs = std::filesystem;

namespace {

/// A 6-trial campaign of 0.5-s trials; `set` is the campaign's `set:` block.
Campaign small_campaign(const std::string& set, const char* scenario = kScenario) {
  std::string text = campaign_text(6, "random", 0);
  text += "set:\n" + set;
  return load_campaign_from_text(text, "test.yaml", scenario, "s.yaml");
}

RunSummary run(const Campaign& c, const std::string& out, bool resume, Shard shard = {},
               std::function<void(std::int64_t)> on_flush = {}) {
  static std::atomic<bool> stop{false};
  stop.store(false);
  RunOptions o;
  o.output = out;
  o.resume = resume;
  o.threads = 1;
  o.progress = false;
  o.shard = shard;
  o.cancel = &stop;
  if (on_flush) o.on_flush = [&, on_flush](std::int64_t d) { on_flush(d); stop.store(true); };
  return run_campaign(c, o);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("a resume refuses a campaign whose set: changed a scenario value, naming the key and both values", "[integrity]") {
  const std::string d = temp_dir();
  const Campaign a = small_campaign("  run.duration: 0.5\n");
  const RunSummary part = run(a, d + "/r.h5", false, {}, [](std::int64_t) {});
  REQUIRE_FALSE(part.complete);
  const Campaign b = small_campaign("  run.duration: 0.6\n");
  const std::string msg = message_of([&] { run(b, d + "/r.h5", true); });
  CHECK_THAT(msg, Catch::Contains("cannot resume") &&
                      Catch::Contains("scenario.run.duration: 0.5 in the file, 0.6 in this campaign"));
  // The partial file is untouched and still resumes with the original campaign.
  const RunSummary rest = run(a, d + "/r.h5", true);
  CHECK(rest.complete);
  fs::remove_all(d);
}

TEST_CASE("a resume refuses a changed base scenario file content, naming the key", "[integrity]") {
  const std::string d = temp_dir();
  const Campaign a = small_campaign("  run.duration: 0.5\n");
  REQUIRE_FALSE(run(a, d + "/r.h5", false, {}, [](std::int64_t) {}).complete);
  std::string scen = kScenario;
  scen.replace(scen.find("controller: {dt: 0.001}"), 23, "controller: {dt: 0.001, k4: 13}");
  const Campaign b = small_campaign("  run.duration: 0.5\n", scen.c_str());
  const std::string msg = message_of([&] { run(b, d + "/r.h5", true); });
  CHECK_THAT(msg, Catch::Contains("scenario.controller.k4") &&
                      Catch::Contains("13 in this campaign"));
  fs::remove_all(d);
}

TEST_CASE("the record fingerprint ignores names and paths but holds seed, design, dispersions and scenario", "[integrity]") {
  const Campaign a = small_campaign("  run.duration: 0.5\n");
  const std::string fa = record_fingerprint(a);
  CHECK(fa.find("seed: 42\n") != std::string::npos);
  CHECK(fa.find("record_version: ") != std::string::npos);
  CHECK(fa.find("scenario.run.duration: 0.5\n") != std::string::npos);
  CHECK(fa.find("dispersions[0].path: vehicle.mass\n") != std::string::npos);
  const Campaign renamed = load_campaign_from_text(campaign_text(6, "random", 0) + "set:\n  run.duration: 0.5\n", "other.yaml",
                                                   kScenario, "elsewhere/s.yaml");
  CHECK(record_fingerprint(renamed) == fa);
  const Campaign seed = load_campaign_from_text(campaign_text(6, "random", 0) + "set:\n  run.duration: 0.5\n", "test.yaml",
                                                kScenario, "s.yaml", {{}, 43});
  CHECK(fingerprint_differences(fa, "A", record_fingerprint(seed), "B") == std::vector<std::string>{"seed: 42 in A, 43 in B"});
}

TEST_CASE("merge refuses shards run with different scenario values, naming the key", "[integrity]") {
  const std::string d = temp_dir();
  const Campaign a = small_campaign("  run.duration: 0.5\n");
  const Campaign b = small_campaign("  run.duration: 0.6\n");
  REQUIRE(run(a, d + "/p0.h5", false, {0, 2}).complete);
  REQUIRE(run(b, d + "/p1.h5", false, {1, 2}).complete);
  MergeOptions o;
  o.inputs = {d + "/p0.h5", d + "/p1.h5"};
  o.output = d + "/m.h5";
  o.threads = 1;
  const std::string msg = message_of([&] { merge_shards(o); });
  CHECK_THAT(msg, Catch::Contains(d + "/p1.h5") &&
                      Catch::Contains("scenario.run.duration: 0.5 in " + d + "/p0.h5, 0.6 in " + d + "/p1.h5"));
  CHECK_FALSE(fs::exists(d + "/m.h5"));
  fs::remove_all(d);
}

TEST_CASE("a resume of a paired campaign refuses a changed controller override, naming it", "[integrity]") {
  const std::string d = temp_dir();
  auto paired = [](const char* k4) {
    return load_campaign_from_text(campaign_text(6, "random", 0) + "set:\n  run.duration: 0.5\ncontrollers:\n  - {name: a}\n  - {name: b, set: {controller.k4: " +
                                       std::string(k4) + "}}\n",
                                   "paired.yaml", kScenario, "s.yaml");
  };
  const Campaign a = paired("12");
  REQUIRE_FALSE(run(a, d + "/p.h5", false, {}, [](std::int64_t) {}).complete);
  const std::string msg = message_of([&] { run(paired("13"), d + "/p.h5", true); });
  CHECK_THAT(msg, Catch::Contains("cannot resume") && Catch::Contains("controllers[1].set.controller.k4: 12 in the file, 13 in this campaign"));
  CHECK(run(a, d + "/p.h5", true).complete);  // the original campaign still resumes it
  fs::remove_all(d);
}

TEST_CASE("a second writer of the same output is refused while the first runs, even with --overwrite", "[integrity]") {
  const std::string d = temp_dir();
  const Campaign a = small_campaign("  run.duration: 0.5\n");
  int to_parent[2], to_child[2];
  REQUIRE(pipe(to_parent) == 0);
  REQUIRE(pipe(to_child) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {  // the first writer: stops after its first flushed batch until told to go on
    close(to_parent[0]);
    close(to_child[1]);
    int code = 1;
    try {
      RunOptions o;
      o.output = d + "/r.h5";
      o.threads = 1;
      o.progress = false;
      bool first = true;
      o.on_flush = [&](std::int64_t) {
        if (!first) return;
        first = false;
        const char ch = 'x';
        (void)!write(to_parent[1], &ch, 1);
        char go;
        (void)!read(to_child[0], &go, 1);
      };
      code = run_campaign(a, o).complete ? 0 : 1;
    } catch (...) {
    }
    _exit(code);
  }
  close(to_parent[1]);
  close(to_child[0]);
  char ch;
  REQUIRE(read(to_parent[0], &ch, 1) == 1);
  // The second writer, with another seed and --overwrite: refused, the first's file untouched.
  const Campaign b = load_campaign_from_text(campaign_text(6, "random", 0) + "set:\n  run.duration: 0.5\n", "test.yaml", kScenario,
                                             "s.yaml", {{}, 7});
  RunOptions o;
  o.output = d + "/r.h5";
  o.overwrite = true;
  o.threads = 1;
  o.progress = false;
  std::string msg;
  try {
    run_campaign(b, o);
  } catch (const OutputBusy& e) {
    msg = e.what();
  }
  CHECK_THAT(msg, Catch::Contains("another uamc process (pid " + std::to_string(pid) + ")") && Catch::Contains(d + "/r.h5"));
  REQUIRE(fs::exists(in_progress_path(d + "/r.h5")));
  REQUIRE(write(to_child[1], "g", 1) == 1);
  int st = 0;
  waitpid(pid, &st, 0);
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  storage::H5File f = storage::H5File::open_ro(d + "/r.h5");
  CHECK(f.get_attr_int64("/", "seed") == 42);  // the first run's file, whole
  CHECK_FALSE(fs::exists(OutputLock::lock_path(d + "/r.h5")));  // released
  fs::remove_all(d);
}

TEST_CASE("a run killed at any moment of its start leaves a .part that resumes", "[integrity]") {
  const Campaign a = small_campaign("  run.duration: 0.5\n");
  for (int k = 0; k < 4; ++k) {
    const std::string d = temp_dir();
    const std::string out = d + "/r.h5";
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      try {
        run(a, out, false);
      } catch (...) {
      }
      _exit(0);
    }
    // Kill the writer the moment its in-progress file appears (k microseconds later).
    while (!fs::exists(in_progress_path(out)) && !fs::exists(out)) {
    }
    if (k > 0) usleep(static_cast<useconds_t>(200 * k));
    kill(pid, SIGKILL);
    int st = 0;
    waitpid(pid, &st, 0);
    const RunSummary rest = run(a, out, true);
    CHECK(rest.complete);
    fs::remove_all(d);
  }
}

TEST_CASE("a resume of a complete file writes nothing and changes no byte", "[integrity]") {
  const std::string d = temp_dir();
  const Campaign a = small_campaign("  run.duration: 0.5\n");
  REQUIRE(run(a, d + "/r.h5", false).complete);
  auto bytes = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string before = bytes(d + "/r.h5");
  const RunSummary s = run(a, d + "/r.h5", true);
  CHECK(s.complete);
  CHECK(s.already_complete);
  CHECK(s.ran == 0);
  CHECK(s.done == 6);
  CHECK(bytes(d + "/r.h5") == before);
  CHECK_FALSE(fs::exists(in_progress_path(d + "/r.h5")));
  // Still refused for another campaign.
  const Campaign b = small_campaign("  run.duration: 0.6\n");
  CHECK_THAT(message_of([&] { run(b, d + "/r.h5", true); }), Catch::Contains("scenario.run.duration"));
  fs::remove_all(d);
}

namespace {

/// A small tmpfs mounted on a fresh folder (root only); empty when it cannot be mounted.
struct SmallDisk {
  std::string dir;
  explicit SmallDisk(const char* size) {
    const std::string d = temp_dir();
    const std::string cmd = "mount -t tmpfs -o size=" + std::string(size) + " uamc_test_tmpfs " + d + " 2>/dev/null";
    if (std::system(cmd.c_str()) == 0) dir = d;
    else fs::remove_all(d);
  }
  ~SmallDisk() {
    if (dir.empty()) return;
    (void)!std::system(("umount " + dir).c_str());
    fs::remove_all(dir);
  }
  /// Fills every free byte with `name`.
  void fill(const std::string& name) const {
    FILE* f = std::fopen((dir + "/" + name).c_str(), "ab");
    std::vector<char> block(65536, 'x');
    for (std::size_t n = block.size(); n > 0; n /= 2)
      while (std::fwrite(block.data(), 1, n, f) == n && std::fflush(f) == 0) {
      }
    std::fclose(f);
  }
};

}  // namespace

TEST_CASE("a disk that fills during a run loses no trial: the run completes with every record", "[integrity]") {
  const SmallDisk disk("2m");
  if (disk.dir.empty()) {
    WARN("skipped: cannot mount a tmpfs (needs root)");
    return;
  }
  const Campaign a = small_campaign("  run.duration: 0.5\n");
  const std::string ref = temp_dir();
  REQUIRE(run(a, ref + "/r.h5", false).complete);
  static std::atomic<bool> never{false};
  RunOptions o;
  o.output = disk.dir + "/r.h5";
  o.threads = 1;
  o.progress = false;
  o.cancel = &never;
  bool filled = false;
  o.on_flush = [&](std::int64_t) {
    if (!filled) disk.fill("filler");
    filled = true;
  };
  const RunSummary s = run_campaign(a, o);
  CHECK(filled);
  CHECK(s.complete);
  CHECK(read_table(disk.dir + "/r.h5") == read_table(ref + "/r.h5"));
  fs::remove_all(ref);
}

TEST_CASE("a full disk at the start fails with the system's message, leaves no file, and the run resumes once space is freed",
          "[integrity]") {
  const SmallDisk disk("1m");
  if (disk.dir.empty()) {
    WARN("skipped: cannot mount a tmpfs (needs root)");
    return;
  }
  const Campaign a = small_campaign("  run.duration: 0.5\n");
  disk.fill("filler");
  const std::string out = disk.dir + "/r.h5";
  std::string msg;
  try {
    run(a, out, false);
  } catch (const storage::StorageError& e) {
    msg = e.what();
  }
  CHECK_THAT(msg, Catch::Contains("No space left on device"));
  CHECK(msg.find('\n') == std::string::npos);  // one line
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(disk.dir))
    if (e.path().filename() != "filler") left.push_back(e.path().filename().string());
  CHECK(left.empty());
  fs::remove(disk.dir + "/filler");
  const RunSummary s = run(a, out, true);
  CHECK(s.complete);
}
