#include "plant/plant.h"

#include <stdexcept>

#include "plant/bullet_plant.h"
#include "plant/nominal_plant.h"

namespace uamc {

std::unique_ptr<Plant> make_plant(PlantKind kind) {
  switch (kind) {
    case PlantKind::kBullet:
      return std::make_unique<BulletPlant>();
    case PlantKind::kNominal:
      return std::make_unique<NominalPlant>();
  }
  throw std::invalid_argument("make_plant: unknown PlantKind");
}

void Plant::flat_joint_torque_response(const double* y, double* d_dtau) {
  const int n = flat_size();
  double base[kMaxFlatStates];
  PlantInput in;
  flat_derivative(y, in, base);
  for (int j = 0; j < 2; ++j) {
    in.joint_torque.setZero();
    in.joint_torque(j) = 1.0;
    double* col = d_dtau + j * n;
    flat_derivative(y, in, col);
    for (int i = 0; i < n; ++i) col[i] -= base[i];
  }
}

}  // namespace uamc
