// The physics-step study as a work-precision table (docs/PHYSICS_STEP.md):
// for each paper scenario and integration setting, the CPU cost per simulated second and
// the largest relative change of any metric against a reference run at dt/8.
#pragma once

#include <string>

namespace uamc::bench {

/// Runs the three paper scenarios for `duration` simulated seconds with each setting and
/// prints the table to stdout (Markdown). Cost is thread CPU time of one run (the machine
/// may be shared: compare rows of one run, not runs of different days).
/// `filter`: only the settings whose label contains it (the reference always runs).
void print_work_precision_table(double duration, const std::string& filter = "");

/// The dopri5 step on Fig. 4 with the arm's joint loop softened and on the nominal plant: what
/// bounds it (docs/SPEED.md, "What was tried, and what it gave"); and the ark4 step on Fig. 4.
void print_dopri5_step_limits(double duration);

}  // namespace uamc::bench
