#!/usr/bin/env bash
# A full disk, for every command that writes (run, sim, tune, merge, replay, report), on a
# small tmpfs filled before the command starts and at several levels the command runs into.
# Whatever the level: no crash, exit 0 with a complete file or exit 1 with the system's
# message ("No space left on device"); nothing under the final name unless complete; a .part
# left by run or tune resumes once space is freed, keeping its records.
# Needs root (mount); exits 77 (skipped, with the reason) only when the mount is impossible.
set -u
UAMC=$1
SRC=$2
T=$(mktemp -d)
D=$T/disk
mkdir -p "$D"
cleanup() { umount "$D" 2> /dev/null; rm -rf "$T"; }
trap cleanup EXIT
if ! mount -t tmpfs -o size=4m tmpfs "$D" 2> "$T/mount.txt"; then
  echo "SKIPPED: cannot mount a tmpfs (needs root): $(cat "$T/mount.txt")"
  exit 77
fi
fail=0
# A small campaign and tuning (1-s trials) on the normal disk.
sed "s#^scenario: scenarios/#scenario: $SRC/campaigns/scenarios/#; s/run.duration: 10/run.duration: 2/" \
  "$SRC/campaigns/ci_smoke.yaml" > "$T/c.yaml"
sed "s#^campaign: ci_smoke.yaml#campaign: $T/c.yaml#; s/trials: 6/trials: 2/; s/max_evaluations: 16/max_evaluations: 8/; s/heldout: {seed: 8, trials: 12}/heldout: {seed: 8, trials: 2}/" \
  "$SRC/campaigns/tune_ci.yaml" > "$T/t.yaml"
SC="$SRC/campaigns/scenarios/fig5_figure8_moving_arm.yaml"
"$UAMC" run "$T/c.yaml" -o "$T/r.h5" --trials 8 -q > /dev/null || { echo "FAIL: the reference run"; exit 1; }
"$UAMC" run "$T/c.yaml" -o "$T/p0.h5" --trials 8 --shard 0/2 -q > /dev/null
"$UAMC" run "$T/c.yaml" -o "$T/p1.h5" --trials 8 --shard 1/2 -q > /dev/null

fill_leaving() {  # fill the disk so that $1 KiB stay free
  rm -f "$D/fill"
  local avail; avail=$(df -k --output=avail "$D" | tail -1)
  local n=$((avail - $1)); [ $n -gt 0 ] && dd if=/dev/zero of="$D/fill" bs=1k count=$n 2> /dev/null
  sync
}
# attempt NAME FINAL KIND -- command: runs it, checks the outcome; KIND run|tune resume a .part.
attempt() {
  local name=$1 final=$2 kind=$3; shift 4
  "$@" > "$T/out.txt" 2> "$T/err.txt"
  local code=$?
  if [ $code = 0 ]; then
    if [ ! -e "$final" ]; then echo "FAIL: $name: exit 0 but no $final"; fail=1; return; fi
    if [ "$kind" != report ] && ! "$UAMC" check "$final" --integrity-only > /dev/null 2>&1; then
      echo "FAIL: $name: exit 0 but $final does not check"; fail=1; return
    fi
    echo "ok: $name: fits (exit 0, the file checks)"
  elif [ $code = 1 ]; then
    grep -q "No space left on device" "$T/err.txt" || { echo "FAIL: $name: exit 1 without the system's message"; cat "$T/err.txt"; fail=1; }
    [ "$(wc -l < "$T/err.txt")" -le 2 ] || { echo "FAIL: $name: the error is not one line"; cat "$T/err.txt"; fail=1; }
    if [ -e "$final" ]; then echo "FAIL: $name: exit 1 and $final exists"; fail=1; fi
    if ls -a "$D" | grep -q -e '\.partial-' -e '\.creating-'; then echo "FAIL: $name: a temporary file is left"; ls -a "$D"; fail=1; fi
    if ls "$D"/*.lock > /dev/null 2>&1; then echo "FAIL: $name: a lock file is left"; fail=1; fi
    if [ -e "$final.part" ]; then
      rm -f "$D/fill"
      local again=("$@")
      "${again[@]}" --resume > "$T/out2.txt" 2> "$T/err2.txt"
      local rc=$?
      if [ $rc = 0 ] && [ -e "$final" ]; then echo "ok: $name: full (exit 1, .part), resumed after freeing space"
      else echo "FAIL: $name: --resume of the .part exited $rc"; cat "$T/err2.txt"; fail=1; fi
    else
      echo "ok: $name: full (exit 1, nothing left)"
    fi
  else
    echo "FAIL: $name: exit $code (a crash or bad-input code on a full disk)"; cat "$T/err.txt"; fail=1
  fi
  rm -rf "$final" "$final.part" "$D"/fill
}

# The size each output needs, measured on this disk; then levels from none to almost all of it.
sizes() {
  rm -rf "$D"/*
  "$@" > /dev/null 2>&1
  du -sk "$D" | cut -f1
}
sweep() {  # sweep NAME FINAL KIND -- command
  local name=$1 final=$2 kind=$3; shift 4
  local need; need=$(sizes "$@")
  rm -rf "$D"/*
  for k in 0 1 3 5 7 9 20; do
    fill_leaving $((need * k / 10))
    attempt "$name, $((k * 10)) % of its size free" "$final" "$kind" -- "$@"
  done
}
sweep "sim" "$D/t.h5" sim -- "$UAMC" sim "$SC" -o "$D/t.h5" --set run.duration=4
sweep "run" "$D/r.h5" run -- "$UAMC" run "$T/c.yaml" -o "$D/r.h5" --trials 8 -q
sweep "tune" "$D/tu.h5" tune -- "$UAMC" tune "$T/t.yaml" -o "$D/tu.h5" -q --threads 1
sweep "merge" "$D/m.h5" merge -- "$UAMC" merge "$T/p0.h5" "$T/p1.h5" -o "$D/m.h5"
sweep "replay" "$D/rp.h5" replay -- "$UAMC" replay "$T/r.h5" --trial 3 -o "$D/rp.h5"
fill_leaving 0
attempt "report, a full disk" "$D/rep" report -- "$UAMC" report "$T/r.h5" -o "$D/rep" -- --no-nominal --n-boot 10 --sobol-boot 10
fill_leaving 100
attempt "report, 100 KiB free" "$D/rep" report -- "$UAMC" report "$T/r.h5" -o "$D/rep" -- --no-nominal --n-boot 10 --sobol-boot 10

# A disk that fills while a run is under way: it completes (what it writes is preallocated).
rm -rf "$D"/*
"$UAMC" run "$T/c.yaml" -o "$D/big.h5" --trials 120 -q --threads 1 > /dev/null 2> "$T/err.txt" &
pid=$!
sleep 1
fill_leaving 0
wait $pid
code=$?
if [ $code = 0 ] && "$UAMC" check "$D/big.h5" --require 'trials == 120' > /dev/null; then echo "ok: a run the disk fills under completes"
elif [ $code = 1 ] && grep -q "No space left" "$T/err.txt" && [ -e "$D/big.h5.part" ]; then
  rm -f "$D/fill"
  "$UAMC" run "$T/c.yaml" -o "$D/big.h5" --trials 120 -q --threads 1 --resume > /dev/null 2>&1 && echo "ok: a run the disk fills under resumes" || { echo "FAIL: resume after a full disk"; fail=1; }
else echo "FAIL: a run the disk fills under: exit $code"; cat "$T/err.txt"; fail=1; fi

exit $fail
