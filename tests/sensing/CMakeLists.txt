uamc_add_test(test_sensing SOURCES test_sensors.cpp LIBS uamc_sensing)
