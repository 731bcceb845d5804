#!/usr/bin/env bash
# User-visible guarantees of the command line: bad input exits 2 with file:line:col and
# writes nothing; an existing output is never overwritten without --overwrite; a missed
# gate exits 1; a real trace and campaign are written.
set -u
source "$(dirname "$0")/common.sh"
no_file() { if ls "$1"* > /dev/null 2>&1; then echo "FAIL: $2: output file exists"; ls -la "$1"*; fail=1; else echo "ok: $2"; fi; }
has() { if grep -q -- "$1" "$T/err.txt"; then echo "ok: message has '$1'"; else echo "FAIL: message lacks '$1'"; cat "$T/err.txt"; fail=1; fi; }

printf 'vehicle:\n  mass: -1.6\n' > "$T/neg.yaml"
expect 2 "negative mass" -- "$UAMC" sim "$T/neg.yaml" -o "$T/neg.h5"
has "neg.yaml:2:9: error: key 'vehicle.mass': value '-1.6'"
no_file "$T/neg.h5" "no output for a bad scenario"

printf 'vehicle:\n  mass: 1.6\n  inertia: [0.01, 0.01, 0.05, 0, 0, 0]\n' > "$T/tri.yaml"
expect 2 "inertia violating the triangle inequality" -- "$UAMC" sim "$T/tri.yaml" -o "$T/tri.h5"
has "tri.yaml:3"
has "triangle"
no_file "$T/tri.h5" "no output for a bad inertia"

printf 'vehicle:\n  mass: 1.6\n  masss: 2\n' > "$T/typo.yaml"
expect 2 "unknown key" -- "$UAMC" sim "$T/typo.yaml" -o "$T/typo.h5"
has "did you mean"

printf 'vehicle: {mass: [1.6\n' > "$T/syntax.yaml"
expect 2 "YAML syntax error" -- "$UAMC" sim "$T/syntax.yaml" -o "$T/syntax.h5"
has "syntax.yaml:"

printf 't,x,y,z\n0,0,0,-1\n1,0,zero,-1\n' > "$T/wp.csv"
printf 'reference:\n  kind: waypoints\n  waypoints:\n    points: wp.csv\n' > "$T/wp.yaml"
expect 2 "a waypoint CSV with a non-numeric cell" -- "$UAMC" sim "$T/wp.yaml" -o "$T/wp.h5"
has "wp.csv:3:5: error: key 'reference.waypoints.points': value 'zero': expected a number (m) in column y"
no_file "$T/wp.h5" "no output for a bad waypoint CSV"

expect 2 "bad --set path" -- "$UAMC" sim "$SRC/campaigns/scenarios/nominal_figure8.yaml" -o "$T/x.h5" --set controller.k44=3
no_file "$T/x.h5" "no output for a bad --set"

expect 0 "sim writes a trace" -- "$UAMC" sim "$SRC/campaigns/scenarios/nominal_figure8.yaml" -o "$T/ok.h5" --set run.duration=1
[ -s "$T/ok.h5" ] && echo "ok: trace written" || { echo "FAIL: no trace"; fail=1; }
expect 2 "existing output without --overwrite" -- "$UAMC" sim "$SRC/campaigns/scenarios/nominal_figure8.yaml" -o "$T/ok.h5" --set run.duration=1
has "--overwrite"

printf 'scenario: %s\ntrials: 4\ndispersions:\n  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -2, hi: 0}\n' \
  "$SRC/campaigns/scenarios/nominal_figure8.yaml" > "$T/badcamp.yaml"
sed -i "s|scenario: $SRC/campaigns/scenarios/|scenario: ../$(realpath --relative-to="$T/.." "$SRC/campaigns/scenarios")/|" "$T/badcamp.yaml"
expect 2 "campaign drawing a negative mass" -- "$UAMC" run "$T/badcamp.yaml" -o "$T/badcamp.h5"
has "badcamp.yaml:4"
no_file "$T/badcamp.h5" "no output for a bad campaign"

expect 0 "a small campaign runs" -- "$UAMC" run "$SRC/campaigns/ci_smoke.yaml" -o "$T/ci.h5" --trials 4 -q
expect 1 "a missed gate exits 1" -- "$UAMC" check "$T/ci.h5" --require 'p95(rms_pos_err) < 0.000001'
expect 0 "a met gate exits 0" -- "$UAMC" check "$T/ci.h5" --require 'failure_rate == 0' --require 'trials == 4'
expect 2 "a malformed gate exits 2" -- "$UAMC" check "$T/ci.h5" --require 'p95 rms_pos_err < 1'
# Signal gates on stored series: the campaign's every-n-th and worst-k trials, or one trace.
expect 0 "a met signal gate exits 0" -- "$UAMC" check "$T/ci.h5" --signal 'maxabs(p[2], 0, end) < 100' --signal 'pos_err <= envelope(0: 100, end: 100)'
grep -q "PASS maxabs(p\[2\], 0, end) < 100: value .* (the worst of [0-9]* stored successful trials: trial" "$T/out.txt" \
  && echo "ok: signal gate line names the worst stored trial" || { echo "FAIL: signal gate line"; cat "$T/out.txt"; fail=1; }
expect 1 "a missed signal gate exits 1" -- "$UAMC" check "$T/ci.h5" --signal 'max(pos_err) < 0.000001'
expect 2 "a malformed signal gate exits 2" -- "$UAMC" check "$T/ci.h5" --signal 'max(pos_err, 5) < 1'
has "signal:1:15"
expect 2 "a vector signal needs its index" -- "$UAMC" check "$T/ci.h5" --signal 'max(p) < 1'
has "p\[0\]"
expect 2 "tilt needs stored rpy" -- "$UAMC" check "$T/ci.h5" --signal 'max(tilt) < 1'
has "rpy"
expect 0 "a trace takes signal gates" -- "$UAMC" check "$T/ok.h5" --signal 'max(tilt, 0.5, end) < 1.5' --signal 'final(pos_err) < 10'
expect 2 "a trace refuses statistics" -- "$UAMC" check "$T/ok.h5" --require 'failure_rate == 0'
has "--signal gates only"
expect 2 "check needs a gate" -- "$UAMC" check "$T/ci.h5"

expect 0 "replay is bit-identical" -- "$UAMC" replay "$T/ci.h5" --trial 2 -o "$T/r2.h5"
grep -q "bit for bit" "$T/out.txt" && echo "ok: replay identical" || { echo "FAIL: replay not identical"; cat "$T/out.txt"; fail=1; }
want=$(grep '^  ' "$T/out.txt")
expect 0 "replay exports a trial's scenario" -- "$UAMC" replay "$T/ci.h5" --trial 2 --export-scenario "$T/t2.yaml"
expect 0 "sim runs the exported scenario" -- "$UAMC" sim "$T/t2.yaml" -o "$T/t2.h5"
[ "$want" = "$(grep '^  ' "$T/out.txt")" ] && echo "ok: the exported scenario gives the replay's metrics" || { echo "FAIL: exported scenario metrics differ"; fail=1; }
expect 2 "export refuses an existing file without --overwrite" -- "$UAMC" replay "$T/ci.h5" --trial 2 --export-scenario "$T/t2.yaml"
has "--overwrite"
expect 2 "replay needs an output" -- "$UAMC" replay "$T/ci.h5" --trial 2

# Sequential stopping: bad --until exits 2 naming the column and writes nothing; a
# latin_hypercube campaign (trial i depends on the count) is refused.
expect 2 "a malformed --until exits 2" -- "$UAMC" run "$SRC/campaigns/ci_smoke.yaml" -o "$T/u.h5" --until 'halfwidth95(std(rms_pos_err)) < 1'
has "until:1:13"
no_file "$T/u.h5" "no output for a bad --until"
expect 2 "--until refuses a latin_hypercube design" -- "$UAMC" run "$SRC/campaigns/ci_smoke.yaml" -o "$T/u.h5" --until 'upper95(failure_rate) < 0.5'
has "random or sobol"
no_file "$T/u.h5" "no output for a refused --until"

# Worst-case search: writes a scenario file that `uamc sim` replays to the same metric.
printf 'scenario: %s\ntrials: 4\nset: {run.duration: 1, metrics.window_start: 0}\ndispersions:\n  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}\n  - {path: disturbance.force_w, distribution: uniform, lo: -0.5, hi: 0.5}\n' \
  "$(realpath "$SRC/campaigns/scenarios/fig5_figure8_moving_arm.yaml")" > "$T/wc.yaml"
expect 0 "worst writes a scenario" -- "$UAMC" worst "$T/wc.yaml" -o "$T/worst.yaml" --budget 12 --metric rms_pos_err
want=$(sed -n 's/.*outcome success, rms_pos_err = \([^ ]*\)$/\1/p' "$T/out.txt")
expect 0 "sim replays the worst scenario" -- "$UAMC" sim "$T/worst.yaml" -o "$T/worst.h5"
got=$(sed -n 's/^  rms_pos_err = \([^ ]*\) .*/\1/p' "$T/out.txt")
[ -n "$want" ] && [ "$want" = "$got" ] && echo "ok: replayed rms_pos_err $got" || { echo "FAIL: worst rms_pos_err $want, replayed $got"; fail=1; }
expect 2 "worst refuses an unknown metric" -- "$UAMC" worst "$T/wc.yaml" -o "$T/w2.yaml" --metric max_pos_errr
has "did you mean"
no_file "$T/w2.yaml" "no output for a bad metric"

# Exit codes of runtime failures (1, never the bad-input 2) and one-line HDF5 errors.
printf 'not an HDF5 file\n' > "$T/junk.h5"
expect 1 "an unreadable result file exits 1" -- "$UAMC" check "$T/junk.h5" --require 'trials == 4'
has "junk.h5"
[ "$(wc -l < "$T/err.txt")" = 1 ] && echo "ok: one-line error" || { echo "FAIL: error is not one line"; cat "$T/err.txt"; fail=1; }
expect 1 "--verbose adds the HDF5 error stack" -- "$UAMC" check "$T/junk.h5" --require 'trials == 4' --verbose
has "HDF5 error stack"
if command -v flock > /dev/null; then
  flock "$T/busy.h5.lock" sleep 30 &
  holder=$!
  sleep 0.5
  expect 1 "an output another process is writing is refused, even with --overwrite" -- \
    "$UAMC" run "$SRC/campaigns/ci_smoke.yaml" -o "$T/busy.h5" --trials 2 -q --overwrite
  has "another uamc process"
  no_file "$T/busy.h5.part" "no in-progress file for a refused writer"
  kill $holder 2> /dev/null; wait $holder 2> /dev/null
else
  echo "skipped: lock conflict (no flock(1) on this machine)"
fi
# A byte of a completed row's metric changed: check and report refuse the file, naming the trial.
/usr/bin/python3 - "$T/ci.h5" "$T/bad.h5" <<'PY'
import shutil, sys, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r") as f:
    at = f["trials/metrics/rms_pos_err"].id.get_chunk_info(0).byte_offset + 8 * 2
with open(sys.argv[2], "r+b") as g:
    g.seek(at); b = g.read(1); g.seek(at); g.write(bytes([b[0] ^ 1]))
PY
expect 1 "check refuses a damaged file" -- "$UAMC" check "$T/bad.h5" --require 'trials == 4'
has "trial 2 of /trials"
expect 1 "report refuses a damaged file" -- "$UAMC" report "$T/bad.h5" -o "$T/badrep"
has "trial 2 of /trials"
grep -q Traceback "$T/err.txt" && { echo "FAIL: a traceback"; fail=1; } || echo "ok: no traceback"
no_file "$T/badrep" "no report folder for a damaged file"
# Output paths are checked before any work (exit 2); an output naming an input is refused
# even with --overwrite, and the input is left as it was.
mkdir -p "$T/scen" && cp "$SRC/campaigns/scenarios/fig5_figure8_moving_arm.yaml" "$T/scen/"
printf 'scenario: scen/fig5_figure8_moving_arm.yaml\ntrials: 2\nset: {run.duration: 0.5}\ndispersions:\n  - {path: vehicle.mass, distribution: uniform, relative: true, lo: -0.3, hi: 0.3}\n' > "$T/own.yaml"
cp "$T/own.yaml" "$T/own.keep"; cp "$T/scen/fig5_figure8_moving_arm.yaml" "$T/scen.keep"; cp "$T/ci.h5" "$T/ci.keep"
(cd "$T" && "$UAMC" run own.yaml -o '' -q > out.txt 2> err.txt); code=$?
[ "$code" = 2 ] && echo "ok: -o '' (exit 2)" || { echo "FAIL: -o '': exit $code"; cat "$T/err.txt"; fail=1; }
has "expected a file path"
[ -e "$T/.part" ] && { echo "FAIL: -o '' left a .part"; fail=1; } || echo "ok: -o '' left no .part"
printf 'x\n' > "$T/afile"
expect 2 "an output under a file" -- "$UAMC" run "$T/own.yaml" -o "$T/afile/out.h5" -q
has "is a file, not a folder"
expect 2 "an output equal to the campaign file, even with --overwrite" -- "$UAMC" run "$T/own.yaml" -o "$T/own.yaml" -q --overwrite
has "is the input file"
expect 2 "an output equal to the campaign's scenario file, even with --overwrite" -- \
  "$UAMC" run "$T/own.yaml" -o "$T/scen/../scen/fig5_figure8_moving_arm.yaml" -q --overwrite
has "is the input file"
expect 2 "sim onto its scenario file, even with --overwrite" -- "$UAMC" sim "$T/scen/fig5_figure8_moving_arm.yaml" -o "$T/scen/fig5_figure8_moving_arm.yaml" --overwrite
expect 2 "worst onto its campaign file, even with --overwrite" -- "$UAMC" worst "$T/own.yaml" -o "$T/own.yaml" --overwrite --budget 4
expect 2 "replay onto its results file, even with --overwrite" -- "$UAMC" replay "$T/ci.h5" --trial 0 -o "$T/ci.h5" --overwrite
expect 2 "merge onto a shard, even with --overwrite" -- "$UAMC" merge "$T/ci.h5" -o "$T/ci.h5" --overwrite
cmp -s "$T/own.yaml" "$T/own.keep" && cmp -s "$T/scen/fig5_figure8_moving_arm.yaml" "$T/scen.keep" && cmp -s "$T/ci.h5" "$T/ci.keep" \
  && echo "ok: the inputs are unchanged" || { echo "FAIL: an input was changed"; fail=1; }
expect 2 "report -o FILE" -- "$UAMC" report "$T/ci.h5" -o "$T/afile"
has "is a file"
grep -q Traceback "$T/err.txt" && { echo "FAIL: a traceback"; fail=1; } || echo "ok: no traceback"
expect 2 "report onto its results file" -- "$UAMC" report "$T/ci.h5" -o "$T/ci.h5"
# A report process that creates its folder, then fails (as the Python report does on an error).
printf '#!/bin/sh\nmkdir -p "$4"\nexit 3\n' > "$T/failing_python"; chmod +x "$T/failing_python"
expect 3 "a report that fails" -- "$UAMC" report "$T/ci.h5" -o "$T/failed_report" --python "$T/failing_python"
no_file "$T/failed_report" "a failed report leaves no folder"

# Command-line numbers are parsed strictly (issue 11): refused with a short message, nothing
# run or written.
short() { [ "$(wc -c < "$T/err.txt")" -lt 300 ] && echo "ok: short message" || { echo "FAIL: long message"; cat "$T/err.txt"; fail=1; }; }
for bad in 18446744073709551616 -1 1.5 0x10 ''; do
  expect 2 "--seed '$bad'" -- "$UAMC" run "$SRC/campaigns/ci_smoke.yaml" -o "$T/num.h5" --seed "$bad" -q
  has "--seed"
done
for bad in 0/2/3 1x/2 2/2 -1/2 /2 0/ 0 ''; do
  expect 2 "--shard '$bad'" -- "$UAMC" run "$SRC/campaigns/ci_smoke.yaml" -o "$T/num.h5" --shard "$bad" -q
  has "--shard"
done
for bad in 1e15 0 -3 1.5 '' "$(printf '9%.0s' $(seq 300))"; do
  expect 2 "--trials '${bad:0:20}'" -- "$UAMC" run "$SRC/campaigns/ci_smoke.yaml" -o "$T/num.h5" --trials "$bad" -q
  has "--trials"
  short
done
for bad in -0.01 nan .nan inf 1x; do
  expect 2 "--log-period '$bad'" -- "$UAMC" sim "$SRC/campaigns/scenarios/nominal_figure8.yaml" -o "$T/num.h5" --log-period "$bad"
  has "--log-period"
done
no_file "$T/num.h5" "no output for a refused number"

# SIGINT and SIGTERM: exit 130 with the command that resumes, the completed trials in the .part.
for sig in INT TERM; do
  "$UAMC" run "$SRC/campaigns/ci_smoke.yaml" -o "$T/sig$sig.h5" --trials 400 --threads 1 -q > /dev/null 2> "$T/err.txt" &
  pid=$!
  for _ in $(seq 1 200); do [ -e "$T/sig$sig.h5.part" ] && break; sleep 0.05; done
  sleep 1
  kill -$sig $pid
  wait $pid
  code=$?
  [ "$code" = 130 ] && echo "ok: SIG$sig exits 130" || { echo "FAIL: SIG$sig exited $code"; cat "$T/err.txt"; fail=1; }
  has "Resume with"
  [ -e "$T/sig$sig.h5.part" ] && echo "ok: SIG$sig left the .part" || { echo "FAIL: no .part after SIG$sig"; fail=1; }
done

# SIGINT during a tuning: the same, the evaluations so far in the .part (the tuner stops on
# the flag the command line passes it, TuneOptions::cancel).
"$UAMC" tune "$SRC/campaigns/tune_fig5_moving_arm.yaml" -o "$T/tsig.h5" --threads 1 > /dev/null 2> "$T/err.txt" &
pid=$!
for _ in $(seq 1 200); do [ -e "$T/tsig.h5.part" ] && break; sleep 0.05; done
sleep 1
kill -INT $pid
wait $pid
code=$?
[ "$code" = 130 ] && echo "ok: SIGINT ends a tuning with 130" || { echo "FAIL: SIGINT: tune exited $code"; cat "$T/err.txt"; fail=1; }
has "Resume with"
[ -e "$T/tsig.h5.part" ] && echo "ok: the tuning left its .part" || { echo "FAIL: no .part after SIGINT of a tuning"; fail=1; }

expect 0 "--resume of a complete file" -- "$UAMC" run "$SRC/campaigns/ci_smoke.yaml" -o "$T/ci.h5" --trials 4 -q --resume
grep -q "nothing to do" "$T/out.txt" && echo "ok: nothing to do" || { echo "FAIL: resume of a complete file"; cat "$T/out.txt"; fail=1; }

exit $fail
