uamc_add_test(test_plant
  SOURCES test_conservation.cpp test_bullet_defaults.cpp test_frames.cpp test_arm.cpp
          test_nominal.cpp test_allocation.cpp test_threads.cpp test_rotors.cpp test_wind.cpp
  LIBS uamc_plant)
