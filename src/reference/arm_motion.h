// The arm joint references' parameters (the `arm_motion:` section of a scenario); their
// evaluation is evaluate_arm_reference (reference.h).
#pragma once

#include "common/types.h"

namespace uamc {

/// Arm joint references. kFixed: α_d = fixed. kSinusoid: per joint
/// α_d,i = offset_i + amplitude_i sin(2π frequency_i t + phase_i) + rate_i t
/// (paper Fig. 5: α1 = (π/3) sin(π t), α2 = (3π/2) t). kPickPlace: from PickPlaceParams.
enum class ArmMotionKind { kFixed, kSinusoid, kPickPlace };

struct ArmMotionParams {
  ArmMotionKind kind = ArmMotionKind::kFixed;
  Vec2 fixed = Vec2::Zero();
  Vec2 offset = Vec2::Zero();
  Vec2 amplitude = Vec2::Zero();
  Vec2 frequency = Vec2::Zero();  // Hz
  Vec2 phase = Vec2::Zero();      // rad
  Vec2 rate = Vec2::Zero();       // rad/s
};

}  // namespace uamc
