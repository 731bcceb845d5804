add_executable(uamc main.cpp commands.cpp cmd_report.cpp cmd_tune.cpp options.cpp)
target_link_libraries(uamc PRIVATE uamc_cluster uamc_tune uamc_warnings CLI11::CLI11)
set_target_properties(uamc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(uamc PRIVATE UAMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
