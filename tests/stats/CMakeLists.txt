# Anytime-valid bounds, coverage of every interval labelled 95 %, exact CVaR, censoring: pure
# statistics (no physics), seeded; the censoring cases read a small campaign's result file.
uamc_add_test(test_statistics SOURCES test_confidence_sequence.cpp test_interval_coverage.cpp test_cvar_censoring.cpp
              LIBS uamc_campaign Boost::headers)
# The same statistics on stdin for tests/analysis/test_stats_cpp.py (Python == C++, bit for bit).
add_executable(uamc_stats_tool stats_tool.cpp)
target_link_libraries(uamc_stats_tool PRIVATE uamc_stats uamc_warnings)

uamc_add_test(test_subset_simulation SOURCES test_subset_simulation.cpp LIBS uamc_stats Boost::headers)

uamc_add_test(test_signal_gate SOURCES test_signal_gate.cpp LIBS uamc_campaign)
