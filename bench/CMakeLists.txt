# Micro-benchmarks (Google Benchmark). Speed lives here, not in tests.
add_executable(uamc_bench bench_step.cpp)
target_link_libraries(uamc_bench PRIVATE uamc_campaign benchmark::benchmark uamc_warnings)
target_compile_definitions(uamc_bench PRIVATE UAMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
