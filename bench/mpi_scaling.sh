#!/usr/bin/env bash
# Throughput of one campaign with 1 MPI rank x 1 thread, 2 ranks x 1 thread and 1 rank x 2
# threads, measured in one invocation (a benchmark, not a test; docs/CLUSTER.md, "Scaling").
#
#   bench/mpi_scaling.sh [UAMC] [CAMPAIGN] [TRIALS] [REPEATS]
#
# UAMC      an MPI build of uamc (default build/mpi/uamc; cmake --preset mpi)
# CAMPAIGN  default campaigns/ci_smoke.yaml (10-s trials of the paper's moving-arm figure-8)
# TRIALS    trials per run (default 48)
# REPEATS   runs of each configuration, interleaved so that a change in machine load hits
#           every configuration alike (default 3); the fastest run of each is reported
#
# Trials/s uses the campaign's own wall time (the "in X s" of `uamc run`: file creation,
# every trial, the worst_k replay, closing); process start-up, MPI_Init and exit are printed
# separately. Parallel efficiency E = throughput / (P x throughput of 1 x 1), P = ranks x
# threads. The communication cost per trial comes from the fastest 2-rank run
# (UAMC_MPI_STATS=1: records per message and bytes per record, work requests per trial and
# their round trip, rank 0's CPU time per distributed trial and where it saturates;
# docs/CLUSTER.md, "Communication statistics").
set -euo pipefail
cd "$(dirname "$0")/.."
UAMC=$(realpath "${1:-build/mpi/uamc}")
CAMPAIGN=$(realpath "${2:-campaigns/ci_smoke.yaml}")
TRIALS=${3:-48}
REPEATS=${4:-3}
MPIRUN=(mpirun --bind-to none --oversubscribe)
[ "$(id -u)" -eq 0 ] && MPIRUN+=(--allow-run-as-root)
[ -x "$UAMC" ] || { echo "mpi_scaling: $UAMC not found (build it: cmake --preset mpi && cmake --build --preset mpi)" >&2; exit 2; }
D=$(mktemp -d /tmp/uamc_mpi_scaling_XXXXXX)
trap 'rm -rf "$D"' EXIT

calc() { awk "BEGIN { print $* }"; }
declare -A best launch
run_cfg() {  # name ranks threads
  local name=$1 ranks=$2 threads=$3
  local out="$D/$name.h5" log="$D/$name.log" t0 t1 s total
  rm -f "$out" "$out.part"
  local cmd=("$UAMC" run "$CAMPAIGN" --trials "$TRIALS" --threads "$threads" -o "$out" -q)
  [ "$ranks" -gt 1 ] && cmd=("${MPIRUN[@]}" -np "$ranks" "${cmd[@]}")
  # Each run in a session of its own: Linux's autogroup scheduler shares the CPU between
  # sessions, and mpirun starts its ranks in a new one; this treats the three alike.
  command -v setsid > /dev/null && cmd=(setsid -w "${cmd[@]}")
  t0=$(date +%s.%N)
  UAMC_MPI_STATS=1 "${cmd[@]}" > "$log" 2> "$D/$name.err"
  t1=$(date +%s.%N)
  s=$(sed -n 's/.*failed) in \([0-9.e+-]*\) s.*/\1/p' "$log" | head -1)
  total=$(calc "$t1 - $t0")
  printf '  %s: campaign %.3f s (%.2f trials/s), process start-up and exit %.3f s\n' "$name" "$s" \
    "$(calc "$TRIALS / $s")" "$(calc "$total - $s")"
  if [ -z "${best[$name]:-}" ] || (( $(calc "$s < ${best[$name]}") )); then
    best[$name]=$s
    launch[$name]=$(calc "$total - $s")
    cp "$D/$name.err" "$D/$name.best.err"
    cp "$out" "$D/$name.best.h5"
  fi
}

echo "campaign $CAMPAIGN, $TRIALS trials, $REPEATS repeats, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq 1 "$REPEATS"); do
  echo "repeat $r"
  run_cfg 1x1 1 1
  run_cfg 2x1 2 1
  run_cfg 1x2 1 2
done

thr() { calc "$TRIALS / ${best[$1]}"; }
t11=$(thr 1x1)
echo
echo "fastest of $REPEATS (load average now $(cut -d' ' -f1-3 /proc/loadavg)):"
printf '  %-22s %10s %12s %12s\n' configuration "trials/s" speed-up efficiency
for cfg in 1x1:1 2x1:2 1x2:2; do
  name=${cfg%%:*} p=${cfg##*:}
  t=$(thr "$name")
  label="$name"
  case $name in 1x1) label="1 rank x 1 thread" ;; 2x1) label="2 ranks x 1 thread" ;; 1x2) label="1 rank x 2 threads" ;; esac
  printf '  %-22s %10.3f %12.3f %12.3f\n' "$label" "$t" "$(calc "$t / $t11")" "$(calc "$t / ($p * $t11)")"
done
echo "  (process start-up and exit, not counted: 1x1 $(printf %.2f "${launch[1x1]}") s, 2x1 $(printf %.2f "${launch[2x1]}") s, 1x2 $(printf %.2f "${launch[1x2]}") s)"
echo
echo "communication of the fastest 2-rank run (UAMC_MPI_STATS):"
grep '^mpi:' "$D/2x1.best.err" | sed 's/^/  /'
if command -v "$(dirname "$UAMC")/tests/cluster/uamc_results_tool" > /dev/null 2>&1; then
  echo
  "$(dirname "$UAMC")/tests/cluster/uamc_results_tool" compare "$D/1x1.best.h5" "$D/2x1.best.h5" | sed 's/^/  1x1 vs 2x1: /'
  "$(dirname "$UAMC")/tests/cluster/uamc_results_tool" compare "$D/1x1.best.h5" "$D/1x2.best.h5" | sed 's/^/  1x1 vs 1x2: /'
fi
