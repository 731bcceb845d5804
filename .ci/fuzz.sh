#!/usr/bin/env bash
# Fuzzes the scenario, campaign and tuning readers (fuzz/fuzz_readers.cpp) with libFuzzer
# for a bounded time, seeded with every shipped YAML file. Fails on any finding (a crash,
# an exception other than InputError, a leak, undefined behaviour, an input slower than
# 10 s or needing more than 2 GB). Usage: .ci/fuzz.sh [seconds, default 60]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
# The target lives in the debug-asan build (clang, ASan, UBSan), which .ci/asan.sh built.
cmake --preset debug-asan >/dev/null
cmake --build --preset debug-asan --target uamc_fuzz_readers -j "$(nproc)"
corpus="$(mktemp -d)"
trap 'rm -rf "$corpus"' EXIT
find campaigns -name '*.yaml' -exec cp {} "$corpus"/ \;
echo "fuzz: $(ls "$corpus" | wc -l) seed files, ${seconds} s"
build/debug-asan/fuzz/uamc_fuzz_readers "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -max_len=4096 -print_final_stats=1 -artifact_prefix="$corpus/"
