uamc_add_test(test_sampling SOURCES test_sampling.cpp test_distributions.cpp
              LIBS uamc_sampling Boost::headers OpenMP::OpenMP_CXX)

uamc_add_test(test_campaign SOURCES test_campaign.cpp test_campaign_files.cpp test_controllers.cpp test_metric_table.cpp LIBS uamc_campaign)

# Paired trials share their noise realisations (noise key = (seed, trial index)).
uamc_add_test(test_noise_key SOURCES test_noise_key.cpp LIBS uamc_campaign)

uamc_add_test(test_sequential SOURCES test_sequential.cpp LIBS uamc_campaign)

# Anytime-valid bounds, coverage of every interval labelled 95 %, exact CVaR, censoring: pure
# statistics (no physics), seeded.
uamc_add_test(test_statistics SOURCES test_confidence_sequence.cpp test_interval_coverage.cpp test_cvar_censoring.cpp
              LIBS uamc_campaign Boost::headers)
# The same statistics on stdin for tests/analysis/test_stats_cpp.py (Python == C++, bit for bit).
add_executable(uamc_stats_tool stats_tool.cpp)
target_link_libraries(uamc_stats_tool PRIVATE uamc_campaign uamc_warnings)

uamc_add_test(test_subset_simulation SOURCES test_subset_simulation.cpp LIBS uamc_campaign Boost::headers)

uamc_add_test(test_signal_gate SOURCES test_signal_gate.cpp LIBS uamc_campaign)

uamc_add_test(test_export_scenario SOURCES test_export_scenario.cpp LIBS uamc_campaign)

uamc_add_test(test_merge SOURCES test_merge.cpp LIBS uamc_campaign)

uamc_add_test(test_integrity SOURCES test_integrity.cpp LIBS uamc_campaign)

# Single bytes of a partial file changed at known offsets (HDF5's chunk addresses).
uamc_add_test(test_checksums SOURCES test_checksums.cpp LIBS uamc_campaign)
if(TARGET hdf5::hdf5)
  target_link_libraries(test_checksums PRIVATE hdf5::hdf5)
else()
  target_include_directories(test_checksums SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(test_checksums PRIVATE ${HDF5_C_LIBRARIES})
endif()

# Bit-identity of the adaptive law's records (data/adaptive_records.txt, written by this test).
uamc_add_test(test_adaptive_records SOURCES test_adaptive_records.cpp LIBS uamc_campaign)

# The MPI engine (-DUAMC_WITH_MPI=ON): `mpirun -np 2|3 uamc run` against the single-process
# file, MPI resume, MPI shards merged, uamc tune under mpirun (test_mpi.sh; label mpi, run by
# .ci/mpi.sh).
if(UAMC_WITH_MPI)
  add_executable(uamc_results_tool results_tool.cpp)
  target_link_libraries(uamc_results_tool PRIVATE uamc_campaign uamc_warnings)
  find_program(UAMC_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE} REQUIRED)
  add_test(NAME mpi_run_bit_identical_resume_and_shards
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi.sh ${UAMC_MPIEXEC} $<TARGET_FILE:uamc>
                   $<TARGET_FILE:uamc_results_tool> ${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_campaign.yaml
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_tune.yaml
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_paired.yaml)
  set_tests_properties(mpi_run_bit_identical_resume_and_shards PROPERTIES TIMEOUT 600 LABELS mpi)
endif()

uamc_add_test(test_pinned_records SOURCES test_pinned_records.cpp LIBS uamc_campaign)

# uamc run --verify: the selection, the stored disagreement, check's verify_error gate.
uamc_add_test(test_verify SOURCES test_verify.cpp LIBS uamc_campaign)
