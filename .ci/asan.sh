#!/usr/bin/env bash
# CI, the sanitizer part (called by .ci/run): builds the `debug-asan` preset (clang, Debug at
# -O1, ASan and UBSan, every finding fatal) and runs a stated subset of the suite under it, the suites of
# the code that reads untrusted input or manages memory and files by hand, within CI's time:
#   test_config   the located YAML reader, number parser, typed schema, every bad-input case
#   test_storage  the HDF5 wrapper, append tables, series writer, crash recovery
#   test_common   math helpers, RK4 and Dormand-Prince steppers
#   test_control  the controllers: the adaptive law's identities and theorem checks, the
#                 geometric and PX4 laws, the joint PID
#   test_integrity, test_checksums  result files under kills, locks, full disks, corruption
# The other suites (whole campaigns, tuning, Bullet plants) take longer under the sanitizers
# than CI allows on 2 cores; `ctest --preset debug-asan` runs them all (docs/TESTING.md,
# "Sanitizers and fuzzing").
set -euo pipefail
cd "$(dirname "$0")/.."

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
suites=(test_config test_storage test_common test_control test_integrity test_checksums)
cmake --preset debug-asan
cmake --build --preset debug-asan -j "$(nproc)" --target "${suites[@]}"
ctest --preset debug-asan -R "^($(IFS='|'; echo "${suites[*]}")):"
