uamc_add_test(test_common SOURCES test_math.cpp test_dopri5.cpp test_ark43.cpp LIBS uamc_common)
