// What a position/yaw reference gives the controllers at one time.
//
// | paper   | code        | meaning                  |
// |---------|-------------|--------------------------|
// | p_d     | p           | desired UAV CoM, W       |
// | v_d     | v           | ṗ_d                      |
// | v̇_d     | a           | p̈_d                      |
// | v̈_d     | j           | third derivative (jerk)  |
// |  —      | s           | fourth derivative (snap), for the certainty-equivalence ω̇_d |
// | ψ_d     | psi, psi_dot, psi_ddot |               |
#pragma once

#include "common/types.h"

namespace uamc {

struct RefSample {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), a = Vec3::Zero(), j = Vec3::Zero(), s = Vec3::Zero();
  double psi = 0.0, psi_dot = 0.0, psi_ddot = 0.0;
};

}  // namespace uamc
