#!/usr/bin/env bash
# Every numeric option of every command goes through the one number parser with a range:
# out-of-range values, other syntaxes (0x10, inf, nan, 1e999) and negative counts exit 2 with
# one line naming the option, the value and what was expected, before any work or file.
set -u
source "$(dirname "$0")/common.sh"
C="$SRC/campaigns/ci_smoke.yaml"
TU="$SRC/campaigns/tune_ci.yaml"
SC="$SRC/campaigns/scenarios/fig5_figure8_moving_arm.yaml"
"$UAMC" run "$C" -o "$T/r.h5" --trials 2 -q > /dev/null || { echo "FAIL: reference run"; exit 1; }
refuse() {  # refuse OPTION VALUE EXPECTED -- command...
  local opt=$1 val=$2 want=$3; shift 4
  timeout 20 "$@" > "$T/out.txt" 2> "$T/err.txt"
  local got=$?
  if [ $got = 2 ] && grep -q -- "^$opt: error: value '$val': $want" "$T/err.txt" && [ "$(wc -l < "$T/err.txt")" = 1 ]; then
    echo "ok: $* (exit 2)"
  else
    echo "FAIL: $*: exit $got"; cat "$T/err.txt"; fail=1
  fi
  if ls "$T"/o.* "$T"/o.*.part "$T"/o.*.lock > /dev/null 2>&1; then echo "FAIL: $*: output written"; fail=1; rm -f "$T"/o.*; fi
}
refuse --budget 0x10 "expected an integer" -- "$UAMC" worst "$C" -o "$T/o.yaml" --budget 0x10
refuse --budget 3 "expected an integer in \[4, 1000000\]" -- "$UAMC" worst "$C" -o "$T/o.yaml" --budget 3
refuse --local-fraction 0.95 "expected a finite number in \[0, 0.9\]" -- "$UAMC" worst "$C" -o "$T/o.yaml" --local-fraction 0.95
refuse --seed -1 "expected a non-negative integer" -- "$UAMC" worst "$C" -o "$T/o.yaml" --seed -1
refuse --threads 100000 "expected an integer in \[0, 1024\]" -- "$UAMC" worst "$C" -o "$T/o.yaml" --threads 100000
for v in nan inf 1e999 0x10 .inf; do
  refuse --threshold "$v" "expected a finite number" -- "$UAMC" rare "$C" --threshold "$v"
done
refuse --seed -1 "expected a non-negative integer" -- "$UAMC" rare "$C" --threshold 1 --seed -1
refuse --n-per-level 99 "expected an integer in \[100, 10000000\]" -- "$UAMC" rare "$C" --threshold 1 --n-per-level 99
refuse --p0 0.3 "expected one of 0.1, 0.2, 0.25, 0.5" -- "$UAMC" rare "$C" --threshold 1 --p0 0.3
refuse --threads -1 "expected an integer in \[0, 1024\]" -- "$UAMC" rare "$C" --threshold 1 --threads -1
refuse --threads 100000 "expected an integer in \[0, 1024\]" -- "$UAMC" merge "$T/r.h5" -o "$T/o.h5" --threads 100000
refuse --threads -1 "expected an integer in \[0, 1024\]" -- "$UAMC" merge "$T/r.h5" -o "$T/o.h5" --threads -1
refuse --threads 100000 "expected an integer in \[0, 1024\]" -- "$UAMC" tune "$TU" -o "$T/o.h5" --threads 100000
refuse --threads 1.5 "expected an integer" -- "$UAMC" run "$C" -o "$T/o.h5" --threads 1.5
refuse --trials 0 "expected an integer in \[1, 1000000000\]" -- "$UAMC" run "$C" -o "$T/o.h5" --trials 0
refuse --check-every 0 "expected an integer in \[1, 1000000000\]" -- "$UAMC" run "$C" -o "$T/o.h5" --until 'trials > 3' --check-every 0
refuse --min-trials -5 "expected an integer in \[1, 1000000000\]" -- "$UAMC" run "$C" -o "$T/o.h5" --until 'trials > 3' --min-trials -5
refuse --trial -1 "expected an integer in \[0, 999999999\]" -- "$UAMC" replay "$T/r.h5" --trial -1 -o "$T/o.h5"
refuse --trial 1e3 "expected an integer" -- "$UAMC" replay "$T/r.h5" --trial 1e3 -o "$T/o.h5"
refuse --log-period -1 "expected a finite number >= 0 s" -- "$UAMC" sim "$SC" -o "$T/o.h5" --log-period -1
refuse --log-period 0x10 "expected a finite number >= 0 s" -- "$UAMC" sim "$SC" -o "$T/o.h5" --log-period 0x10
exit $fail
