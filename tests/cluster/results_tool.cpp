// Helper of the MPI tests (test_mpi.sh):
//   uamc_results_tool compare A.h5 B.h5
//       exit 0 when every trial record and the time series are bit-identical, else lists
//       the differing datasets and exits 1;
//   uamc_results_tool compare-tune A.h5 B.h5
//       the same for two tuning files (every dataset of /evaluations and /heldout but the
//       wall times and the evaluation rows' CRCs, which cover them, and the best evaluation);
//   uamc_results_tool compare-controllers A.h5 B.h5
//       the same for two paired campaign files: every dataset below /controllers (each
//       controller's overrides, scenario and trial table), bit for bit;
//   uamc_results_tool partial CAMPAIGN.yaml OUT.h5
//       runs the campaign single-process with one thread and interrupts it after its first
//       flushed batch, leaving OUT.h5.part for a resumed run (exit 0 when it did).
#include <cstdio>
#include <string>

#include "campaign/campaign.h"
#include "campaign/runner.h"
#include "campaign/results_compare.h"

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  try {
    if (cmd == "compare" && argc == 4) {
      const auto d = uamc::testing::compare_results(argv[2], argv[3]);
      for (const auto& x : d) std::printf("differs: %s\n", x.c_str());
      if (d.empty()) std::printf("identical trial records and time series: %s %s\n", argv[2], argv[3]);
      return d.empty() ? 0 : 1;
    }
    if (cmd == "compare-tune" && argc == 4) {
      // Tuning files: every evaluation and held-out dataset, but not the wall times.
      std::vector<std::string> d;
      const uamc::storage::H5File fa = uamc::storage::H5File::open_ro(argv[2]), fb = uamc::storage::H5File::open_ro(argv[3]);
      for (const char* g : {"/evaluations", "/heldout"})
        if (fa.has(g) || fb.has(g)) {
          if (!fa.has(g) || !fb.has(g)) d.push_back(g);
          // /evaluations/crc: each evaluation row's CRC-32 covers its wall time too, so it
          // differs with it (the held-out trial rows' CRCs have no wall time: compared)
          else uamc::testing::compare_tree(fa, fb, g, std::string(g) == "/evaluations" ? std::vector<std::string>{"wall_time_s", "crc"}
                                                                                     : std::vector<std::string>{"wall_time_s"}, d);
        }
      if (fa.get_attr_int64("/", "best_evaluation") != fb.get_attr_int64("/", "best_evaluation")) d.push_back("best_evaluation");
      for (const auto& x : d) std::printf("differs: %s\n", x.c_str());
      if (d.empty()) std::printf("identical evaluations and held-out records: %s %s\n", argv[2], argv[3]);
      return d.empty() ? 0 : 1;
    }
    if (cmd == "compare-controllers" && argc == 4) {
      std::vector<std::string> d;
      const uamc::storage::H5File fa = uamc::storage::H5File::open_ro(argv[2]), fb = uamc::storage::H5File::open_ro(argv[3]);
      if (!fa.has("/controllers") || !fb.has("/controllers")) d.push_back("/controllers");
      else uamc::testing::compare_tree(fa, fb, "/controllers", {}, d);
      for (const auto& x : d) std::printf("differs: %s\n", x.c_str());
      if (d.empty()) std::printf("identical tables of every controller: %s %s\n", argv[2], argv[3]);
      return d.empty() ? 0 : 1;
    }
    if (cmd == "partial" && argc == 4) {
      const uamc::Campaign c = uamc::load_campaign(argv[2]);
      uamc::RunOptions o;
      o.output = argv[3];
      o.threads = 1;
      o.progress = false;
      o.cancel = &uamc::interrupt_flag();
      o.on_flush = [](std::int64_t) { uamc::interrupt_flag().store(true); };
      const uamc::RunSummary s = uamc::run_campaign(c, o);
      std::printf("partial: %lld of %lld trials in %s\n", static_cast<long long>(s.done), static_cast<long long>(s.total),
                  s.final_path.c_str());
      return !s.complete && s.done > 0 ? 0 : 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uamc_results_tool: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "usage: uamc_results_tool compare A.h5 B.h5 | compare-tune A.h5 B.h5 | compare-controllers A.h5 B.h5 | partial CAMPAIGN.yaml OUT.h5\n");
  return 2;
}
