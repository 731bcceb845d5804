uamc_add_test(test_sampling SOURCES test_sampling.cpp test_distributions.cpp
              LIBS uamc_sampling Boost::headers OpenMP::OpenMP_CXX)

uamc_add_test(test_campaign SOURCES test_campaign.cpp test_campaign_files.cpp LIBS uamc_campaign)
