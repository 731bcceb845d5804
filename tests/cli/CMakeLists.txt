add_test(NAME cli_exit_codes_and_no_partial_output
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:uamc> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_exit_codes_and_no_partial_output PROPERTIES TIMEOUT 300)
