# uamc_campaign: the campaign description and its reader, the engine (trials in parallel,
# records to a sink), result and trace files, resume, replay, `--verify` and `uamc check`.
add_library(uamc_campaign STATIC output_file.cpp trace_file.cpp campaign.cpp campaign_reader.cpp campaign_resolved.cpp
                                 support_check.cpp engine.cpp result_file.cpp interrupt.cpp progress.cpp runner.cpp
                                 replay.cpp check.cpp sequential.cpp verify.cpp)
target_link_libraries(uamc_campaign PUBLIC uamc_sim uamc_config uamc_storage uamc_sampling uamc_stats OpenMP::OpenMP_CXX
                                    PRIVATE Boost::headers uamc_warnings)
