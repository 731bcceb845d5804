add_library(uamc_sim STATIC trial.cpp truth.cpp trial_observer.cpp error_controlled_loop.cpp plant_side.cpp metrics.cpp)
target_link_libraries(uamc_sim PUBLIC uamc_integrate uamc_control uamc_plant uamc_sensing uamc_reference uamc_common PRIVATE uamc_warnings)
