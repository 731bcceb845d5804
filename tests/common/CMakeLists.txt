uamc_add_test(test_common SOURCES test_math.cpp LIBS uamc_common)
