#!/usr/bin/env bash
# COBYLA with every tolerance 0 ends up proposing a NaN point: the tuning records it as a
# failed evaluation and stops with a clear message (exit 0, the best found so far), not an
# error blamed on the tuning file; an interrupted run of it resumes to the same end.
set -u
source "$(dirname "$0")/common.sh"
sed "s#^scenario: scenarios/#scenario: $SRC/campaigns/scenarios/#; s/run.duration: 10/run.duration: 1/; s/every_nth: 4/every_nth: 0/" \
  "$SRC/campaigns/ci_smoke.yaml" > "$T/c.yaml"
sed "s#^campaign: ci_smoke.yaml#campaign: $T/c.yaml#; s/trials: 6/trials: 2/; s/heldout: {seed: 8, trials: 12}/heldout: {seed: 8, trials: 2}/; s/algorithm: {.*}/algorithm: {name: cobyla, max_evaluations: 1000, initial_step: 0.05, xtol_rel: 0, xtol_abs: 0, ftol_rel: 0, ftol_abs: 0}/" \
  "$SRC/campaigns/tune_ci.yaml" > "$T/t.yaml"
"$UAMC" tune "$T/t.yaml" -o "$T/a.h5" --threads 1 > "$T/out.txt" 2> "$T/err.txt"
code=$?
n=$(sed -n 's/^\([0-9]*\) evaluations .*stopped by nonfinite_proposal.*/\1/p' "$T/out.txt")
if [ $code = 0 ] && [ -n "$n" ] && grep -q "proposed non-finite gains (NaN) at evaluation" "$T/err.txt" && ! grep -q "error" "$T/err.txt"; then
  echo "ok: the NaN proposal stops the search after $n evaluations (exit 0)"
else
  echo "FAIL: exit $code"; grep -v "^tune: eval" "$T/err.txt" | head; tail -3 "$T/out.txt"; fail=1
fi
/usr/bin/python3 - "$T/a.h5" <<'PY' && echo "ok: the last evaluation is recorded as failed (objective inf, NaN gains, infeasible)" || { echo "FAIL: the last evaluation"; fail=1; }
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    ev = f["evaluations"]
    rows = int(ev.attrs["rows"])
    obj = ev["objective"][:rows]
    gains = [ev["gains"][k][:rows] for k in ev["gains"]]
    ok = np.isinf(obj[-1]) and all(np.isnan(g[-1]) for g in gains) and not ev["feasible"][rows - 1]
    ok = ok and np.all(np.isfinite(obj[:-1])) and f.attrs["stop_reason"] == "nonfinite_proposal"
sys.exit(0 if ok else 1)
PY
"$UAMC" check "$T/a.h5" --integrity-only > /dev/null && echo "ok: the file verifies" || { echo "FAIL: the file does not verify"; fail=1; }
# Interrupted part way, then resumed: the same end, the evaluations taken from the file.
"$UAMC" tune "$T/t.yaml" -o "$T/b.h5" --threads 1 -q > /dev/null 2>&1 &
pid=$!
sleep 0.8
kill -INT $pid; wait $pid
if [ -e "$T/b.h5.part" ]; then
  "$UAMC" tune "$T/t.yaml" -o "$T/b.h5" --threads 1 -q --resume > "$T/out2.txt" 2> "$T/err2.txt"
  code=$?
  m=$(sed -n 's/^\([0-9]*\) evaluations (\([0-9]*\) run now, \([0-9]*\) taken.*stopped by nonfinite_proposal.*/\1 \3/p' "$T/out2.txt")
  if [ $code = 0 ] && [ "${m%% *}" = "$n" ] && [ "${m##* }" -gt 0 ]; then echo "ok: resumed to the same $n evaluations (${m##* } from the file)"
  else echo "FAIL: resume: exit $code, '$m'"; cat "$T/err2.txt" | grep -v "^tune:" | head; fail=1; fi
else
  echo "ok: (the tuning had finished before the interrupt; nothing to resume)"
fi
exit $fail
