add_test(NAME cli_exit_codes_and_no_partial_output
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:uamc> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_exit_codes_and_no_partial_output PROPERTIES TIMEOUT 300)

# Fault injection (docs/GUARANTEES.md): a full disk on a small tmpfs, file systems without
# flock (the noflock LD_PRELOAD shim), a .part or lock file removed or replaced during a run,
# bit flips over every dataset of a complete file, a kill during a merge.
add_library(uamc_noflock SHARED noflock.c)
add_test(NAME faults_full_disk
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_faults_disk.sh $<TARGET_FILE:uamc> ${PROJECT_SOURCE_DIR})
set_tests_properties(faults_full_disk PROPERTIES TIMEOUT 240 SKIP_RETURN_CODE 77)
add_test(NAME faults_locks
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_faults_lock.sh $<TARGET_FILE:uamc> ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:uamc_noflock>)
set_tests_properties(faults_locks PROPERTIES TIMEOUT 240)
add_test(NAME input_limits
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_input_limits.sh $<TARGET_FILE:uamc> ${PROJECT_SOURCE_DIR})
set_tests_properties(input_limits PROPERTIES TIMEOUT 120)
add_test(NAME cli_numeric_options
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_options.sh $<TARGET_FILE:uamc> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_numeric_options PROPERTIES TIMEOUT 120)
add_test(NAME faults_bit_flips_and_killed_merge
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_faults_bitflip.sh $<TARGET_FILE:uamc> ${PROJECT_SOURCE_DIR})
set_tests_properties(faults_bit_flips_and_killed_merge PROPERTIES TIMEOUT 240)
add_test(NAME tune_nonfinite_proposal
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_tune_nonfinite.sh $<TARGET_FILE:uamc> ${PROJECT_SOURCE_DIR})
set_tests_properties(tune_nonfinite_proposal PROPERTIES TIMEOUT 120)
