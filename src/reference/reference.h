// Desired trajectories with the analytic derivatives the controller needs: the position/yaw
// reference (dispatched over the registry of reference/kinds.h; RefSample in sample.h) and
// the arm joint references.
//
// | paper   | code        | meaning                  |
// |---------|-------------|--------------------------|
// | α_d     | alpha, alpha_dot, alpha_ddot | arm joint references |
#pragma once

#include "common/types.h"
#include "reference/arm_motion.h"
#include "reference/kinds.h"
#include "reference/sample.h"

namespace uamc {

struct ArmRefSample {
  Vec2 alpha = Vec2::Zero(), alpha_dot = Vec2::Zero(), alpha_ddot = Vec2::Zero();
};

/// Pure functions of time and parameters.
RefSample evaluate_reference(const ReferenceParams& ref, double t);
ArmRefSample evaluate_arm_reference(const ArmMotionParams& arm, const ReferenceParams& ref, double t);

/// Whether the payload is attached to the end effector at time t (pick-and-place only).
bool payload_attached(const ReferenceParams& ref, double t);

}  // namespace uamc
