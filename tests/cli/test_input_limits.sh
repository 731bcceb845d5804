#!/usr/bin/env bash
# Inputs are bounded when they are read: a waypoint table of at most 10000 rows (CSV or
# inline), a CSV file of at most 16 MiB (/dev/zero is refused at once), so that whatever runs
# can be merged and replayed from its result file; an alias bomb names its key.
set -u
source "$(dirname "$0")/common.sh"
has() { if grep -q -- "$1" "$T/err.txt"; then echo "ok: message has '$1'"; else echo "FAIL: message lacks '$1'"; cat "$T/err.txt"; fail=1; fi; }
SC="$SRC/campaigns/scenarios/fig5_figure8_moving_arm.yaml"
rows() { /usr/bin/python3 -c 'import sys
n = int(sys.argv[1])
print("t,x,y,z")
for i in range(n): print(f"{i*0.01:.2f},{0.001*i:.4f},0,1")' "$1"; }
rows 10000 > "$T/wp.csv"
rows 10001 > "$T/wp_big.csv"
campaign() { printf 'scenario: %s\ntrials: 2\nseed: 1\nset:\n  run.duration: 0.5\n  reference.kind: waypoints\n  reference.waypoints.points: %s\n' "$SC" "$1"; }
campaign "$T/wp.csv" > "$T/c.yaml"
campaign "$T/wp_big.csv" > "$T/c_big.yaml"

expect 0 "a campaign of 10000 waypoints runs" -- "$UAMC" run "$T/c.yaml" -o "$T/r.h5" -q
expect 0 "its file merges" -- "$UAMC" merge "$T/r.h5" -o "$T/m.h5"
expect 0 "its trial replays" -- "$UAMC" replay "$T/r.h5" --trial 1 -o "$T/rp.h5"
expect 2 "10001 waypoints are refused when the campaign is read" -- "$UAMC" run "$T/c_big.yaml" -o "$T/rb.h5" -q
has "wp_big.csv:10002:1: error: key 'set.reference.waypoints.points'"
has "expected at most 10000 waypoints"
[ ! -e "$T/rb.h5" ] && [ ! -e "$T/rb.h5.part" ] && echo "ok: nothing written" || { echo "FAIL: output written"; fail=1; }
start=$(date +%s)
expect 2 "a waypoint file that never ends (/dev/zero) is refused" -- "$UAMC" sim "$SC" -o "$T/z.h5" --set reference.kind=waypoints --set reference.waypoints.points=/dev/zero
has "at most 16 MiB"
[ $(( $(date +%s) - start )) -le 5 ] && echo "ok: at once" || { echo "FAIL: /dev/zero took over 5 s"; fail=1; }
/usr/bin/python3 -c 'print("run: {duration: 1}\nreference:\n  kind: waypoints\n  waypoints:\n    points: [" + ", ".join(f"[{i}, 0, 0, 1]" for i in range(10001)) + "]")' > "$T/inline.yaml"
expect 2 "10001 inline waypoints are refused" -- "$UAMC" sim "$T/inline.yaml" -o "$T/z.h5"
has "inline.yaml:5:"
has "reference.waypoints.points\[10000\]"
printf 'a: &a [1,1,1,1,1,1,1,1,1,1]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a]\nc: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b]\nd: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c]\ndisturbance:\n  force_w: [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d]\n' > "$T/bomb.yaml"
expect 2 "an alias bomb is refused" -- "$UAMC" sim "$T/bomb.yaml" -o "$T/z.h5"
has "bomb.yaml:6:"
has "key 'disturbance.force_w"
exit $fail
