#!/usr/bin/env bash
# No record mixed when the lock cannot protect the output: flock(2) unsupported (the noflock
# shim: ENOSYS, as Lustre `noflock`), the lock file or the .part removed during a run, a
# stale exclusive lock left by a killed run. A run never renames a .part it does not own.
set -u
UAMC=$1
SRC=$2
SHIM=$3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fail=1; }
sed "s#^scenario: scenarios/#scenario: $SRC/campaigns/scenarios/#" "$SRC/campaigns/ci_smoke.yaml" > "$T/c.yaml"
seed_of() { /usr/bin/python3 -c 'import h5py,sys; print(int(h5py.File(sys.argv[1],"r").attrs["seed"]))' "$1"; }
# A run long enough (about 5 s) to act on while it runs; waits until its .part exists.
start_run() {  # start_run OUT [env...]
  local out=$1; shift
  env "$@" "$UAMC" run "$T/c.yaml" -o "$out" --trials 150 -q --threads 1 > "$T/a.out" 2> "$T/a.err" &
  first=$!
  for _ in $(seq 100); do [ -e "$out.part" ] && break; sleep 0.05; done
}

# 1. Without flock: the exclusive lock file refuses the second writer, which says why.
start_run "$T/d.h5" LD_PRELOAD="$SHIM"
grep -q "does not support flock" "$T/a.err" && ok "the run says flock is unavailable and which lock it uses" || { bad "no note on the lock"; cat "$T/a.err"; }
grep -q "^host " "$T/d.h5.lock" && grep -q "^pid $first" "$T/d.h5.lock" && ok "the lock file names host and pid" || bad "lock file contents: $(cat "$T/d.h5.lock")"
LD_PRELOAD="$SHIM" "$UAMC" run "$T/c.yaml" -o "$T/d.h5" --trials 40 -q --overwrite --seed 7 > /dev/null 2> "$T/err.txt"
[ $? = 1 ] && grep -q "another uamc process (pid $first) is writing this output on host " "$T/err.txt" && ok "a second writer without flock is refused (exit 1), naming the owner" || { bad "second writer without flock"; cat "$T/err.txt"; }
wait $first; code=$?
[ $code = 0 ] && [ "$(seed_of "$T/d.h5")" = 20261213 ] && ok "the first run's file is its own (seed 20261213)" || bad "first run: exit $code, seed $(seed_of "$T/d.h5" 2>&1)"
[ ! -e "$T/d.h5.lock" ] && ok "the lock file is removed" || bad "lock file left"

# 2. The lock file deleted during a run (local disk, flock): the second writer replaces the
# .part; the first must not rename it (identity check), and says where its own records went.
rm -f "$T/d.h5"
start_run "$T/d.h5"
rm -f "$T/d.h5.lock"
"$UAMC" run "$T/c.yaml" -o "$T/d.h5" --trials 20 -q --overwrite --seed 7 > /dev/null 2>&1
wait $first; code=$?
[ $code = 1 ] && grep -q "was replaced by another file while this run wrote it" "$T/a.err" && ok "the first run notices its .part was replaced (exit 1)" || { bad "first run after lock removal: exit $code"; cat "$T/a.err"; }
[ "$(seed_of "$T/d.h5")" = 7 ] && ok "d.h5 is the second run's (seed 7), not a mix" || bad "d.h5 seed $(seed_of "$T/d.h5")"
orphan=$(ls "$T"/d.h5.part.orphan-* 2> /dev/null | head -1)
[ -n "$orphan" ] && [ "$(seed_of "$orphan")" = 20261213 ] && ok "the first run's records are saved in $(basename "$orphan")" || bad "no orphan copy"
rm -f "$T"/d.h5*

# 3. The same without flock, the lock file removed: the same protection.
start_run "$T/d.h5" LD_PRELOAD="$SHIM"
rm -f "$T/d.h5.lock"
LD_PRELOAD="$SHIM" "$UAMC" run "$T/c.yaml" -o "$T/d.h5" --trials 20 -q --overwrite --seed 7 > /dev/null 2>&1
wait $first; code=$?
[ $code = 1 ] && [ "$(seed_of "$T/d.h5")" = 7 ] && ok "without flock too, no rename of another's .part" || bad "noflock, lock removed: exit $code"
rm -f "$T"/d.h5*

# 4. The .part deleted during a run: stopped at its next flush with a clear message, records saved.
start_run "$T/d.h5"
rm -f "$T/d.h5.part"
wait $first; code=$?
[ $code = 1 ] && grep -q "d.h5.part: was removed while this run wrote it" "$T/a.err" && ok "a removed .part is detected (exit 1)" || { bad "removed .part: exit $code"; cat "$T/a.err"; }
! grep -q "filesystem error" "$T/a.err" && ok "no raw filesystem error" || bad "raw filesystem error"
orphan=$(ls "$T"/d.h5.part.orphan-* 2> /dev/null | head -1)
if [ -n "$orphan" ]; then
  mv "$orphan" "$T/d.h5.part"
  "$UAMC" run "$T/c.yaml" -o "$T/d.h5" --trials 150 -q --threads 2 --resume > /dev/null 2>&1 && ok "the saved records resume" || bad "resume of the saved records"
else bad "no orphan copy of a removed .part"; fi
rm -f "$T"/d.h5*

# 5. A stale exclusive lock (kill -9 without flock): the next run of this host takes it over.
start_run "$T/d.h5" LD_PRELOAD="$SHIM"
kill -9 $first; wait $first 2> /dev/null
[ -e "$T/d.h5.lock" ] && ok "kill -9 leaves the exclusive lock file" || bad "no lock file after kill -9"
LD_PRELOAD="$SHIM" "$UAMC" run "$T/c.yaml" -o "$T/d.h5" --trials 150 -q --threads 2 --resume > /dev/null 2> "$T/err.txt"
[ $? = 0 ] && grep -q "removed the stale lock of pid $first" "$T/err.txt" && ok "a stale lock of a dead process is taken over, and said so" || { bad "stale lock"; cat "$T/err.txt"; }
# A lock of another host cannot be checked: refused, naming it.
printf 'uamc-lock\nhost elsewhere\npid 1\ntoken x\n' > "$T/e.h5.lock"
LD_PRELOAD="$SHIM" "$UAMC" run "$T/c.yaml" -o "$T/e.h5" --trials 2 -q > /dev/null 2> "$T/err.txt"
[ $? = 1 ] && grep -q "(pid 1) is writing this output on host elsewhere" "$T/err.txt" && ok "a lock of another host is refused, naming it" || { bad "foreign lock"; cat "$T/err.txt"; }
# One its owner stopped touching long ago (a crashed node): stale, taken over.
printf 'uamc-lock\nhost elsewhere\npid 1\ntoken x\n' > "$T/s.h5.lock"
touch -d '20 minutes ago' "$T/s.h5.lock"
LD_PRELOAD="$SHIM" "$UAMC" run "$T/c.yaml" -o "$T/s.h5" --trials 2 -q > /dev/null 2> "$T/err.txt"
[ $? = 0 ] && grep -q "removed the stale lock of pid 1 on host elsewhere, not touched for" "$T/err.txt" && [ ! -e "$T/s.h5.lock" ] \
  && ok "a lock of another host not touched for 20 minutes is taken over, and said so" || { bad "silent foreign lock"; cat "$T/err.txt"; }
LD_PRELOAD="$SHIM" "$UAMC" run "$T/c.yaml" -o "$T/e.h5" --trials 2 -q --no-lock > /dev/null 2> "$T/err.txt"
[ $? = 0 ] && grep -q "not locked (--no-lock)" "$T/err.txt" && ok "--no-lock runs, and says it is not locked" || { bad "--no-lock"; cat "$T/err.txt"; }

# 6. A tuning renames only its own .part too.
sed "s#^campaign: ci_smoke.yaml#campaign: $T/c.yaml#" "$SRC/campaigns/tune_ci.yaml" > "$T/t.yaml"
"$UAMC" tune "$T/t.yaml" -o "$T/tu.h5" -q --threads 1 > /dev/null 2> "$T/a.err" &
first=$!
for _ in $(seq 100); do [ -e "$T/tu.h5.part" ] && break; sleep 0.05; done
sleep 0.3
rm -f "$T/tu.h5.part"
wait $first; code=$?
[ $code = 1 ] && grep -q "tu.h5.part: was removed while this tuning wrote it" "$T/a.err" && [ ! -e "$T/tu.h5" ] && ok "a tuning whose .part is removed does not rename (exit 1)" || { bad "tuning, removed .part: exit $code"; cat "$T/a.err"; }
exit $fail
