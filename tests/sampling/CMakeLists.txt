uamc_add_test(test_sampling SOURCES test_sampling.cpp test_saltelli.cpp test_distributions.cpp
              LIBS uamc_sampling Boost::headers OpenMP::OpenMP_CXX)
