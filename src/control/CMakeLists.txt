add_library(uamc_control STATIC controller.cpp adaptive_backstepping.cpp geometric.cpp px4_cascade.cpp joint_pid.cpp)
target_link_libraries(uamc_control PUBLIC uamc_integrate uamc_common uamc_reference PRIVATE uamc_warnings)
