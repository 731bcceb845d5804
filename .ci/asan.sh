#!/usr/bin/env bash
# CI, the sanitizer part (called by .ci/run): builds the `debug-asan` preset (Debug, ASan and
# UBSan, every finding fatal) and runs a stated subset of the suite under it, the suites of
# the code that reads untrusted input or manages memory and files by hand, within CI's time:
#   test_config   the located YAML reader, number parser, typed schema, every bad-input case
#   test_storage  the HDF5 wrapper, append tables, series writer, crash recovery
#   test_common   math helpers, RK4 and Dormand-Prince steppers
#   test_control  the adaptive law's identities, the theorem checks, the joint PID
# The whole suite also runs clean under this preset (`ctest --preset debug-asan`), but takes
# longer than CI allows on 2 cores; README.md, "Sanitizers and fuzzing", says how to run it.
set -euo pipefail
cd "$(dirname "$0")/.."

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
suites=(test_config test_storage test_common test_control)
cmake --preset debug-asan
cmake --build --preset debug-asan -j "$(nproc)" --target "${suites[@]}"
ctest --preset debug-asan -R "^($(IFS='|'; echo "${suites[*]}")):"
