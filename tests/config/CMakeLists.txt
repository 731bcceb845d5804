uamc_add_test(test_config SOURCES test_scenario_yaml.cpp test_bad_input.cpp test_shipped_scenarios.cpp test_input_reader.cpp test_waypoints_input.cpp
              LIBS uamc_config)
