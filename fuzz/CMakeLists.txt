# uamc_fuzz_readers: the libFuzzer target of the scenario, campaign and tuning readers
# (configure with the `fuzz` preset: clang, ASan, UBSan; run with .ci/fuzz.sh).
add_executable(uamc_fuzz_readers fuzz_readers.cpp)
target_link_libraries(uamc_fuzz_readers PRIVATE uamc_tune uamc_campaign uamc_config)
target_compile_definitions(uamc_fuzz_readers PRIVATE UAMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(uamc_fuzz_readers PRIVATE -fsanitize=fuzzer)
