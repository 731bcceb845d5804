uamc_add_test(test_control SOURCES test_identities.cpp test_theorem.cpp test_joint_pid.cpp test_geometric.cpp test_px4.cpp
              test_law_reads.cpp LIBS uamc_control uamc_config)
