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

}  // namespace uamc
