// Paired campaigns (`controllers:` in docs/CAMPAIGN.md): every controller flies the same
// trials (common random numbers), each controller's table equals the record of the
// single-controller campaign of that controller bit for bit, a failing controller's trials
// are recorded while the others go on, and resume, shards, merge, replay and check work
// per controller.
#include <catch2/catch.hpp>

#include <filesystem>

#include "campaign/check.h"
#include "campaign/merge.h"
#include "campaign/replay.h"
#include "campaign_fixture.h"
#include "sim/outcome.h"

using namespace uamc;
using namespace uamc::testing;
namespace fs = std::filesystem;

namespace {

/// The fixture campaign with a `controllers:` list (YAML text of the list's entries).
Campaign paired(int trials, const std::string& controllers) {
  return load_campaign_from_text(campaign_text(trials) + "controllers:\n" + controllers, "paired.yaml", kScenario, "s.yaml");
}

/// The fixture campaign with a controller's overrides as its `set:` map.
Campaign single(int trials, const std::string& set) {
  return load_campaign_from_text(campaign_text(trials) + "set: " + set + "\n", "single.yaml", kScenario, "s.yaml");
}

RunSummary run_to(const Campaign& c, const std::string& out, int threads, Shard shard = {}, bool resume = false,
                  std::function<void(std::int64_t)> hook = {}) {
  RunOptions o;
  o.output = out;
  o.cancel = &interrupt_flag();  // the tests interrupt through the process flag, as the CLI does
  o.threads = threads;
  o.shard = shard;
  o.resume = resume;
  o.progress = false;
  o.on_flush = std::move(hook);
  return run_campaign(c, o);
}

const std::string kTwo =
    "  - {name: table3}\n"
    "  - {name: stiff, set: {controller.k4: 12, 'joints.kp[0]': 30}}\n";

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST_CASE("every controller of a paired campaign flies the same drawn parameters", "[campaign][controllers]") {
  const Campaign c = paired(6, kTwo);
  REQUIRE(c.n_controllers() == 2);
  const TrialFactory f(c);
  for (std::int64_t i = 0; i < 6; ++i) {
    std::vector<double> a, b;
    const Scenario sa = f.make(i, &a, 0), sb = f.make(i, &b, 1);
    CHECK(a == b);
    CHECK(sa.vehicle.mass == sb.vehicle.mass);
    CHECK(sa.controller.k4 != sb.controller.k4);
    CHECK(sb.controller.k4 == 12);
  }
}

TEST_CASE("a paired campaign's per-controller tables equal the single-controller campaigns' records bit for bit",
          "[campaign][controllers]") {
  const std::string d = temp_dir();
  REQUIRE(run_to(paired(6, kTwo), d + "/paired.h5", 2).complete);
  REQUIRE(run_to(single(6, "{}"), d + "/table3.h5", 1).complete);
  REQUIRE(run_to(single(6, "{controller.k4: 12, 'joints.kp[0]': 30}"), d + "/stiff.h5", 1).complete);
  const TableBytes p0 = read_table(d + "/paired.h5", "/controllers/table3/trials");
  const TableBytes p1 = read_table(d + "/paired.h5", "/controllers/stiff/trials");
  REQUIRE(p0.status == std::vector<std::uint8_t>(6, 1));
  CHECK(p0 == read_table(d + "/table3.h5"));
  CHECK(p1 == read_table(d + "/stiff.h5"));
  CHECK_FALSE(p0 == p1);  // the gains matter: the comparison is not vacuous
  // The selected series too (every_nth and the worst k of each controller).
  storage::H5File fp = storage::H5File::open_ro(d + "/paired.h5"), fs1 = storage::H5File::open_ro(d + "/stiff.h5");
  CHECK(fp.read_array_double("/controllers/stiff/timeseries/pos_err").data == fs1.read_array_double("/timeseries/pos_err").data);
  CHECK(fp.read_array_int64("/controllers/stiff/timeseries/trial_index").data ==
        fs1.read_array_int64("/timeseries/trial_index").data);
  CHECK(fp.get_attr_strings("/", "controllers") == std::vector<std::string>{"table3", "stiff"});
  CHECK_FALSE(fp.has("/trials"));
  fs::remove_all(d);
}

TEST_CASE("a failing controller's trials are recorded while the other controllers' trials go on", "[campaign][controllers]") {
  // u0 = 1 mN: a_hat u is below the thrust guard at t = 0, so every trial of `broken` ends
  // with singular_thrust; `table3` flies the same trials to the end.
  const std::string d = temp_dir();
  const RunSummary s = run_to(paired(6, "  - {name: broken, set: {controller.u0: 0.001}}\n  - {name: table3}\n"), d + "/p.h5", 2);
  REQUIRE(s.complete);
  CHECK(s.failures == 6);
  const TableBytes broken = read_table(d + "/p.h5", "/controllers/broken/trials");
  const TableBytes ok = read_table(d + "/p.h5", "/controllers/table3/trials");
  CHECK(broken.status == std::vector<std::uint8_t>(6, 1));
  CHECK(broken.outcome == std::vector<std::int32_t>(6, static_cast<std::int32_t>(Outcome::kSingularThrust)));
  CHECK(ok.outcome == std::vector<std::int32_t>(6, static_cast<std::int32_t>(Outcome::kSuccess)));
  REQUIRE(run_to(single(6, "{}"), d + "/table3.h5", 2).complete);
  CHECK(ok == read_table(d + "/table3.h5"));
  fs::remove_all(d);
}

TEST_CASE("an interrupted paired campaign resumes, and its shards merge, to the uninterrupted file", "[campaign][controllers]") {
  const Campaign c = paired(8, kTwo);
  const std::string d = temp_dir();
  REQUIRE(run_to(c, d + "/full.h5", 2).complete);
  interrupt_flag().store(false);
  const RunSummary part = run_to(c, d + "/int.h5", 2, {}, false, [](std::int64_t) { interrupt_flag().store(true); });
  interrupt_flag().store(false);
  REQUIRE(part.interrupted);
  REQUIRE(part.done < 16);
  REQUIRE(run_to(c, d + "/int.h5", 2, {}, true).complete);
  REQUIRE(run_to(c, d + "/s0.h5", 1, {0, 2}).complete);
  REQUIRE(run_to(c, d + "/s1.h5", 1, {1, 2}).complete);
  MergeOptions m;
  m.inputs = {d + "/s1.h5", d + "/s0.h5"};
  m.output = d + "/merged.h5";
  m.threads = 2;
  REQUIRE(merge_shards(m).shards == 2);
  for (const char* g : {"/controllers/table3/trials", "/controllers/stiff/trials"}) {
    INFO(g);
    CHECK(read_table(d + "/int.h5", g) == read_table(d + "/full.h5", g));
    CHECK(read_table(d + "/merged.h5", g) == read_table(d + "/full.h5", g));
  }
  storage::H5File a = storage::H5File::open_ro(d + "/merged.h5"), b = storage::H5File::open_ro(d + "/full.h5");
  CHECK(a.read_array_double("/controllers/stiff/timeseries/pos_err").data == b.read_array_double("/controllers/stiff/timeseries/pos_err").data);
  fs::remove_all(d);
}

TEST_CASE("replay names the controller of a paired file and reproduces its record", "[campaign][controllers]") {
  const std::string d = temp_dir();
  REQUIRE(run_to(paired(4, kTwo), d + "/p.h5", 2).complete);
  const ReplayResult r = replay_trial(d + "/p.h5", 2, d + "/t.h5", false, "stiff");
  CHECK(r.recorded);
  CHECK(r.identical);
  CHECK(message_of([&] { replay_trial(d + "/p.h5", 2, d + "/u.h5", false); }).find("name one with --controller (table3, stiff)") != std::string::npos);
  CHECK(message_of([&] { replay_trial(d + "/p.h5", 2, d + "/u.h5", false, "stif"); }).find("did you mean 'stiff'?") != std::string::npos);
  CHECK_FALSE(fs::exists(d + "/u.h5"));
  fs::remove_all(d);
}

TEST_CASE("check gates compare statistics of two controllers", "[campaign][controllers]") {
  const std::string d = temp_dir();
  REQUIRE(run_to(paired(6, "  - {name: broken, set: {controller.u0: 0.001}}\n  - {name: table3}\n"), d + "/p.h5", 2).complete);
  const CheckReport rep = check_requirements(
      d + "/p.h5", {"failure_rate@broken > failure_rate@table3", "failures@broken == 6", "p95(rms_pos_err@table3) <= max(rms_pos_err@table3)",
                    "min(rms_pos_err@table3) <= mean(rms_pos_err@table3)", "failure_rate@table3 > failure_rate@broken"});
  REQUIRE(rep.lines.size() == 5);
  CHECK(rep.lines[0].rfind("PASS failure_rate@broken = 1 > failure_rate@table3 = 0", 0) == 0);
  CHECK(rep.lines[1].rfind("PASS", 0) == 0);
  CHECK(rep.lines[2].rfind("PASS", 0) == 0);
  CHECK(rep.lines[3].rfind("PASS", 0) == 0);
  CHECK(rep.lines[4].rfind("FAIL", 0) == 0);
  CHECK_FALSE(rep.all_passed);
  CHECK(message_of([&] { check_requirements(d + "/p.h5", {"p95(rms_pos_err) < 1"}); }).find("several controllers (broken, table3)") != std::string::npos);
  CHECK(message_of([&] { check_requirements(d + "/p.h5", {"p95(rms_pos_err@tabel3) < 1"}); }).find("did you mean 'table3'?") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("bad controllers entries are located and explained", "[campaign][controllers]") {
  const std::string msg = message_of([] {
    paired(4,
           "  - {name: a, set: {vehicle.mass: 2}}\n"
           "  - {name: a}\n"
           "  - {name: 'x y'}\n"
           "  - {name: c, set: {controller.a_hat0: 0.5}}\n"
           "  - {name: d, set: {controller.k4: fast}}\n"
           "  - {name: e, sett: {}}\n");
  });
  INFO(msg);
  CHECK(msg.find("paired.yaml:") != std::string::npos);
  CHECK(msg.find("controllers[0].set.vehicle.mass") != std::string::npos);
  CHECK(msg.find("controller.* and joints.* paths only") != std::string::npos);
  CHECK(msg.find("controllers[1].name") != std::string::npos);
  CHECK(msg.find("controller named twice") != std::string::npos);
  CHECK(msg.find("letters, digits, _ and - only") != std::string::npos);
  CHECK(msg.find("dispersed by dispersions[4]") != std::string::npos);
  CHECK(msg.find("controllers[4].set.controller.k4") != std::string::npos);
  CHECK(msg.find("did you mean 'set'?") != std::string::npos);
}
