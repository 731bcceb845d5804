#include "reference/reference.h"

#include <array>
#include <cmath>

#include "reference/kinds/blends.h"

namespace uamc {
namespace {

// One logistic joint transition from a to b centred at c.
ArmRefSample arm_logistic(const Vec2& a, const Vec2& b, double rate, double c, double t) {
  const blend::Logistic L = blend::logistic(rate * (t - c));
  ArmRefSample s;
  s.alpha = a + (b - a) * L.s[0];
  s.alpha_dot = (b - a) * (rate * L.s[1]);
  s.alpha_ddot = (b - a) * (rate * rate * L.s[2]);
  return s;
}

using Evaluator = RefSample (*)(const ReferenceParams&, double);

// evaluate_kind<K> for every kind, indexed by ReferenceKind.
constexpr auto kEvaluators = []<class... Ks>(KindList<Ks...>) {
  return std::array<Evaluator, sizeof...(Ks)>{&evaluate_kind<Ks>...};
}(ReferenceKinds{});

}  // namespace

RefSample evaluate_reference(const ReferenceParams& ref, double t) {
  const auto i = static_cast<std::size_t>(ref.kind);
  return i < kEvaluators.size() ? kEvaluators[i](ref, t) : RefSample{};
}

ArmRefSample evaluate_arm_reference(const ArmMotionParams& arm, const ReferenceParams& ref, double t) {
  ArmRefSample s;
  switch (arm.kind) {
    case ArmMotionKind::kFixed: s.alpha = arm.fixed; break;
    case ArmMotionKind::kSinusoid:
      for (int i = 0; i < 2; ++i) {
        s.alpha(i) = arm.offset(i) + arm.rate(i) * t;
        s.alpha_dot(i) = arm.rate(i);
        s.alpha_ddot(i) = 0.0;
        if (arm.amplitude(i) == 0.0) continue;
        const double w = 2.0 * kPi * arm.frequency(i);
        const double x = w * t + arm.phase(i);
        const double sx = std::sin(x), cx = std::cos(x);
        s.alpha(i) += arm.amplitude(i) * sx;
        s.alpha_dot(i) += arm.amplitude(i) * w * cx;
        s.alpha_ddot(i) = -arm.amplitude(i) * w * w * sx;
      }
      break;
    case ArmMotionKind::kPickPlace: {
      const PickPlaceParams& q = ref.get<PickPlaceParams>();
      // Each transition is used on the half-interval around its centre.
      if (t < 0.5 * (q.t_extend1 + q.t_retract_arm1))
        s = arm_logistic(q.arm_home, q.arm_extended, q.arm_rate, q.t_extend1, t);
      else if (t < 0.5 * (q.t_retract_arm1 + q.t_extend2))
        s = arm_logistic(q.arm_extended, q.arm_home, q.arm_rate, q.t_retract_arm1, t);
      else if (t < 0.5 * (q.t_extend2 + q.t_retract_arm2))
        s = arm_logistic(q.arm_home, q.arm_extended, q.arm_rate, q.t_extend2, t);
      else
        s = arm_logistic(q.arm_extended, q.arm_home, q.arm_rate, q.t_retract_arm2, t);
      break;
    }
  }
  return s;
}

bool payload_attached(const ReferenceParams& ref, double t) {
  if (ref.kind != kind_id<PickPlace>) return false;
  const PickPlaceParams& q = ref.get<PickPlaceParams>();
  return t >= q.t_grasp && t < q.t_release;
}

}  // namespace uamc
