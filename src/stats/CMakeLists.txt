# uamc_stats: the statistics of a campaign's trials and the gates on them: sample statistics
# and exact CVaR, distribution-free and binomial intervals, anytime-valid confidence sequences,
# censored metrics, the requirement expressions of `uamc check` and `run --until`, signal gates
# on stored time series, and subset simulation for rare events. No physics: it reads metric
# names (sim/metrics.h) and result-file datasets (storage).
add_library(uamc_stats STATIC statistics.cpp intervals.cpp confidence_sequence.cpp censoring.cpp stat_expr.cpp
                              subset_simulation.cpp signal_gate.cpp signal_check.cpp)
target_link_libraries(uamc_stats PUBLIC uamc_sim uamc_config uamc_storage
                                 PRIVATE Boost::headers uamc_warnings)
