# uamc_plant: the plants (Bullet multibody and the paper's nominal model (4)).
# Bullet is linked PUBLIC so that every user of bullet_model.h gets -DBT_USE_DOUBLE_PRECISION
# (mixing float and double Bullet headers is an ODR violation); the imported target's include
# directory is a SYSTEM include, so Bullet's own warnings never reach our -Wall -Wextra.
add_library(uamc_plant STATIC
  plant.cpp
  flat_rk4.cpp
  bullet_model.cpp
  bullet_plant.cpp
  nominal_plant.cpp
  rotors.cpp
  actuators.cpp
  wind.cpp
  external.cpp)
target_link_libraries(uamc_plant PUBLIC uamc_integrate uamc_common PkgConfig::BULLET PRIVATE uamc_warnings)
