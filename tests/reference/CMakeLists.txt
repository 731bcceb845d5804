uamc_add_test(test_reference SOURCES test_reference.cpp test_waypoints.cpp LIBS uamc_reference)
