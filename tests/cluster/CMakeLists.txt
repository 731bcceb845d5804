uamc_add_test(test_merge SOURCES test_merge.cpp LIBS uamc_cluster)

# The MPI engine (-DUAMC_WITH_MPI=ON): `mpirun -np 2|3 uamc run` against the single-process
# file, MPI resume, MPI shards merged, uamc tune under mpirun (test_mpi.sh; label mpi, run by
# .ci/mpi.sh).
if(UAMC_WITH_MPI)
  add_executable(uamc_results_tool results_tool.cpp)
  target_link_libraries(uamc_results_tool PRIVATE uamc_campaign uamc_warnings)
  target_include_directories(uamc_results_tool PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  find_program(UAMC_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE} REQUIRED)
  add_test(NAME mpi_run_bit_identical_resume_and_shards
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi.sh ${UAMC_MPIEXEC} $<TARGET_FILE:uamc>
                   $<TARGET_FILE:uamc_results_tool> ${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_campaign.yaml
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_tune.yaml
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_paired.yaml)
  set_tests_properties(mpi_run_bit_identical_resume_and_shards PROPERTIES TIMEOUT 600 LABELS mpi)
endif()
