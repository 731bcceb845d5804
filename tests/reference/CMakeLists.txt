uamc_add_test(test_reference SOURCES test_reference.cpp LIBS uamc_reference)
