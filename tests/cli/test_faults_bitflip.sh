#!/usr/bin/env bash
# One flipped bit in any dataset of a complete campaign file (trials, params, metrics, status,
# CRCs, stored texts, the series, their index and time grid) is found by `uamc check` (and
# `--integrity-only`) and by `uamc report`, which runs the same verification: exit 1 naming
# the damage, never 0, never a crash. A kill during `uamc merge` leaves no output file.
set -u
source "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
sed "s#^scenario: scenarios/#scenario: $SRC/campaigns/scenarios/#; s/run.duration: 10/run.duration: 2/" \
  "$SRC/campaigns/ci_smoke.yaml" > "$T/c.yaml"
"$UAMC" run "$T/c.yaml" -o "$T/r.h5" --trials 8 -q > /dev/null || { echo "FAIL: reference run"; exit 1; }
"$UAMC" check "$T/r.h5" --integrity-only > /dev/null || { echo "FAIL: the intact file does not verify"; exit 1; }
# Every dataset and the file offset of its first stored byte (for a vlen string, its heap id).
"$PY" - "$T/r.h5" > "$T/datasets.txt" <<'PYEOF'
import sys, h5py
def visit(name, obj):
    if not isinstance(obj, h5py.Dataset):
        return
    if obj.chunks:
        info = obj.id.get_chunk_info(0) if obj.id.get_num_chunks() else None
        off = info.byte_offset if info else None
    else:
        off = obj.id.get_offset()
    if off is not None:
        print(f"/{name} {off}")
with h5py.File(sys.argv[1], "r") as f:
    f.visititems(visit)
    # A stored text's bytes live in the global heap: flip one of them too (found by content).
    raw = open(sys.argv[1], "rb").read()
    def texts(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind == "O":
            v = obj[()]
            v = v if isinstance(v, bytes) else v.encode()
            at = raw.find(v)
            if v and at >= 0 and raw.find(v, at + 1) < 0:
                print(f"/{name}(text) {at + len(v) // 2}")
    f.visititems(texts)
PYEOF
n=$(wc -l < "$T/datasets.txt")
meaningless=""
[ "$n" -ge 30 ] && echo "ok: $n datasets to damage" || { echo "FAIL: only $n datasets found"; fail=1; }
# A flip that no check sees must be meaningless: every dataset reads back as before.
same_values() {
  "$PY" - "$T/r.h5" "$T/b.h5" <<'PYEOF'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
names = []
a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
for n in names:
    x, y = a[n][()], b[n][()]
    if isinstance(x, np.ndarray):
        if x.tobytes() != y.tobytes():
            sys.exit(1)
    elif x != y:
        sys.exit(1)
PYEOF
}
while read -r ds off; do
  for bit in 0; do
    cp "$T/r.h5" "$T/b.h5"
    "$PY" -c 'import sys
p, off, bit = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
with open(p, "r+b") as g:
    g.seek(off); b = g.read(1); g.seek(off); g.write(bytes([b[0] ^ (1 << bit)]))' "$T/b.h5" "$off" "$bit"
    "$UAMC" check "$T/b.h5" --integrity-only > /dev/null 2> "$T/err1.txt"; c1=$?
    "$UAMC" check "$T/b.h5" --require 'trials == 8' > /dev/null 2> "$T/err2.txt"; c2=$?
    "$UAMC" report "$T/b.h5" -o "$T/rep" -- --no-nominal --n-boot 10 --sobol-boot 10 > /dev/null 2> "$T/err3.txt"; c3=$?
    if [ $c1 = 1 ] && [ $c2 = 1 ] && [ $c3 = 1 ] && [ ! -e "$T/rep" ] && cmp -s "$T/err1.txt" "$T/err3.txt"; then
      echo "ok: bit $bit of $ds: check, check --require and report refuse it (exit 1): $(cut -c1-110 "$T/err1.txt" | sed "s#$T/##")"
    elif [ $c1 = 0 ] && [ $c2 = 0 ] && same_values; then
      echo "ok: bit $bit of $ds: meaningless: every dataset reads back unchanged (check and report accept the file)"
      meaningless="$meaningless $ds"
    else
      echo "FAIL: bit $bit of $ds: check --integrity-only $c1, check --require $c2, report $c3"; cat "$T/err1.txt" "$T/err3.txt"; fail=1
    fi
    rm -rf "$T/rep"
  done
done < "$T/datasets.txt"

echo "flips that change nothing a reader sees:${meaningless:- none}"

# A kill during a merge (SIGKILL at several moments): no output file, and a second merge works.
"$UAMC" run "$T/c.yaml" -o "$T/p0.h5" --trials 8 --shard 0/2 -q > /dev/null
"$UAMC" run "$T/c.yaml" -o "$T/p1.h5" --trials 8 --shard 1/2 -q > /dev/null
for delay in 0.01 0.03 0.06 0.1; do
  "$UAMC" merge "$T/p0.h5" "$T/p1.h5" -o "$T/m.h5" > /dev/null 2>&1 &
  pid=$!
  sleep $delay
  kill -9 $pid 2> /dev/null
  wait $pid 2> /dev/null
  if [ -e "$T/m.h5" ]; then
    "$UAMC" check "$T/m.h5" --integrity-only > /dev/null && echo "ok: merge killed after $delay s had already finished: its file verifies" || { echo "FAIL: a killed merge left a damaged m.h5"; fail=1; }
  else
    echo "ok: merge killed after $delay s: no m.h5"
  fi
  rm -f "$T/m.h5" "$T"/.m.h5.partial-*
  "$UAMC" merge "$T/p0.h5" "$T/p1.h5" -o "$T/m.h5" > /dev/null && "$UAMC" check "$T/m.h5" --integrity-only > /dev/null \
    && echo "ok: the merge after it completes" || { echo "FAIL: merge after a killed merge"; fail=1; }
  rm -f "$T/m.h5"
done
# An empty or truncated .part is named as such on --resume and left as it is; a garbage or
# truncated shard exits 1 in merge, as an unreadable file does in every command.
: > "$T/e.h5.part"
"$UAMC" run "$T/c.yaml" -o "$T/e.h5" --trials 8 -q --resume > /dev/null 2> "$T/err.txt"
[ $? = 1 ] && grep -q "e.h5.part: is empty (0 bytes)" "$T/err.txt" && [ ! -s "$T/e.h5.part" ] \
  && echo "ok: --resume of an empty .part: exit 1, said, left empty" || { echo "FAIL: empty .part"; cat "$T/err.txt"; ls -la "$T/e.h5.part"; fail=1; }
head -c 20000 "$T/r.h5" > "$T/e.h5.part"
"$UAMC" run "$T/c.yaml" -o "$T/e.h5" --trials 8 -q --resume > /dev/null 2> "$T/err.txt"
[ $? = 1 ] && [ "$(stat -c %s "$T/e.h5.part")" = 20000 ] && echo "ok: --resume of a truncated .part: exit 1, left as it is" || { echo "FAIL: truncated .part"; cat "$T/err.txt"; fail=1; }
printf 'garbage\n' > "$T/g.h5"
head -c 20000 "$T/p1.h5" > "$T/tr.h5"
for bad in g.h5 tr.h5; do
  "$UAMC" merge "$T/p0.h5" "$T/$bad" -o "$T/m.h5" > /dev/null 2> "$T/err.txt"
  [ $? = 1 ] && grep -q "$bad: cannot read it as a campaign result file" "$T/err.txt" && echo "ok: merge of an unreadable shard ($bad) exits 1" || { echo "FAIL: merge $bad"; cat "$T/err.txt"; fail=1; }
done

# Shards of another record version are refused by name; of another uamc revision (same
# record version) merged with a warning, each shard's version recorded in the merged file.
cp "$T/p1.h5" "$T/q1.h5"
"$PY" - "$T/q1.h5" "$T/versions.txt" <<'PYEOF'
import re, sys, zlib, h5py
with h5py.File(sys.argv[1], "r+") as f:
    fp = f["record_fingerprint"][()].decode()
    v = int(re.search(r"^record_version: (\d+)$", fp, re.M).group(1))  # this uamc's version
    fp = fp.replace(f"record_version: {v}\n", f"record_version: {v - 1}\n")
    open(sys.argv[2], "w").write(f"{v} {v - 1}")
    attrs = dict(f["record_fingerprint"].attrs)
    del f["record_fingerprint"]
    f["record_fingerprint"] = fp
    for k, v in attrs.items():
        f["record_fingerprint"].attrs[k] = v
    f["record_fingerprint"].attrs["crc32"] = zlib.crc32(fp.encode())
PYEOF
read -r V_NOW V_OLD < "$T/versions.txt"
"$UAMC" merge "$T/p0.h5" "$T/q1.h5" -o "$T/m.h5" > /dev/null 2> "$T/err.txt"
[ $? = 2 ] && grep -q "records are of record version $V_OLD" "$T/err.txt" && [ ! -e "$T/m.h5" ] \
  && echo "ok: a shard of another record version is refused (exit 2), naming both versions" || { echo "FAIL: record versions"; cat "$T/err.txt"; fail=1; }
cp "$T/p1.h5" "$T/q1.h5"
"$PY" -c 'import sys, h5py; f = h5py.File(sys.argv[1], "r+"); f.attrs["git_revision"] = "0123456789ab"; f.close()' "$T/q1.h5"
"$UAMC" merge "$T/p0.h5" "$T/q1.h5" -o "$T/m.h5" > /dev/null 2> "$T/err.txt"
code=$?
[ $code = 0 ] && grep -q "^warning: .*q1.h5 was written by uamc .* (0123456789ab)" "$T/err.txt" \
  && "$PY" -c 'import sys, h5py; v = [s.decode() if isinstance(s, bytes) else s for s in h5py.File(sys.argv[1], "r").attrs["shard_versions"]]; sys.exit(0 if len(v) == 2 and "0123456789ab" in v[1] and sys.argv[2] in v[0] else 1)' "$T/m.h5" "record version $V_NOW" \
  && echo "ok: shards of different revisions merge with a warning; shard_versions records both" || { echo "FAIL: revisions: exit $code"; cat "$T/err.txt"; fail=1; }
exit $fail
