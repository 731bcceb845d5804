#include "control/controller.h"

#include <stdexcept>

#include "control/adaptive_backstepping.h"
#include "control/geometric.h"
#include "control/px4_cascade.h"

namespace uamc {

std::unique_ptr<Controller> make_controller(const ControllerParams& params) {
  switch (params.kind) {
    case ControllerKind::kAdaptiveBackstepping:
      return std::make_unique<AdaptiveBacksteppingController>(params);
    case ControllerKind::kBackstepping: {
      // The non-adaptive baseline: the same law with every adaptation gain zero, so that â,
      // d̂_f, Ĵ_v and d̂_τ keep their initial values.
      ControllerParams k = params;
      k.lambda = 0;
      k.k_df = 0;
      k.k_dtau = 0;
      k.gamma.setZero();
      return std::make_unique<AdaptiveBacksteppingController>(k);
    }
    case ControllerKind::kGeometric:
      return std::make_unique<GeometricController>(params, false);
    case ControllerKind::kGeometricIntegral:
      return std::make_unique<GeometricController>(params, true);
    case ControllerKind::kPx4Cascade:
      return std::make_unique<Px4CascadeController>(params);
  }
  throw std::invalid_argument("make_controller: unknown ControllerKind");
}

}  // namespace uamc
