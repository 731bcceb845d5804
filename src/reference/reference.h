// Desired trajectories with the analytic derivatives the controller needs.
//
// | paper   | code        | meaning                  |
// |---------|-------------|--------------------------|
// | p_d     | p           | desired UAV CoM, W       |
// | v_d     | v           | ṗ_d                      |
// | v̇_d     | a           | p̈_d                      |
// | v̈_d     | j           | third derivative (jerk)  |
// |  —      | s           | fourth derivative (snap), for the certainty-equivalence ω̇_d |
// | ψ_d     | psi, psi_dot, psi_ddot |               |
// | α_d     | alpha, alpha_dot, alpha_ddot | arm joint references |
#pragma once

#include "common/types.h"
#include "model/scenario.h"

namespace uamc {

struct RefSample {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), a = Vec3::Zero(), j = Vec3::Zero(), s = Vec3::Zero();
  double psi = 0.0, psi_dot = 0.0, psi_ddot = 0.0;
};

struct ArmRefSample {
  Vec2 alpha = Vec2::Zero(), alpha_dot = Vec2::Zero(), alpha_ddot = Vec2::Zero();
};

/// Pure functions of time and parameters.
RefSample evaluate_reference(const ReferenceParams& ref, double t);
ArmRefSample evaluate_arm_reference(const ArmMotionParams& arm, const ReferenceParams& ref, double t);

/// Whether the payload is attached to the end effector at time t (pick-and-place only).
bool payload_attached(const ReferenceParams& ref, double t);

}  // namespace uamc
