#!/usr/bin/env bash
# Rank 0's cost per distributed trial, measured, and the worker count at which it saturates
# (a benchmark, not a test; docs/CLUSTER.md, "Scaling").
#
#   bench/mpi_rank0_cost.sh [UAMC] [RANKS] [TRIALS] [TRIAL_CPU_S]
#
# UAMC         an MPI build of uamc (default build/mpi/uamc; cmake --preset mpi)
# RANKS        MPI ranks of one thread each, oversubscribing the machine (default 8)
# TRIALS       trials of bench/mpi_rank0_cost.yaml, 1-s Fig. 5 trials (default 3000)
# TRIAL_CPU_S  CPU time of one trial of the campaign to extrapolate to (default 0.23, a
#              100-s trial of campaigns/fig5_moving_arm_wide.yaml)
#
# Short trials on many ranks keep rank 0 busy, so its cost per trial (the time its
# communication thread spends handling messages: receiving, decoding and writing every
# worker's record, answering work requests; UAMC_MPI_STATS=1) is measured against a high
# trial rate. That cost c0 bounds rank 0's
# capacity to 1/c0 trials/s; W workers each finishing a trial every TRIAL_CPU_S demand
# W/TRIAL_CPU_S, so rank 0 saturates at W_sat = TRIAL_CPU_S/c0 and the efficiency at W
# workers is at most min(1, W_sat/W). The same run checks that the MPI file holds the
# single-process file's trial records (uamc_results_tool compare, when built).
set -euo pipefail
cd "$(dirname "$0")/.."
UAMC=$(realpath "${1:-build/mpi/uamc}")
RANKS=${2:-8}
TRIALS=${3:-3000}
TRIAL_CPU=${4:-0.23}
CAMPAIGN=$(realpath bench/mpi_rank0_cost.yaml)
TOOL=$(dirname "$UAMC")/tests/campaign/uamc_results_tool
MPIRUN=(mpirun --bind-to none --oversubscribe)
[ "$(id -u)" -eq 0 ] && MPIRUN+=(--allow-run-as-root)
[ -x "$UAMC" ] || { echo "mpi_rank0_cost: $UAMC not found (build it: cmake --preset mpi && cmake --build --preset mpi)" >&2; exit 2; }
D=$(mktemp -d /tmp/uamc_mpi_rank0_XXXXXX)
trap 'rm -rf "$D"' EXIT

UAMC_MPI_STATS=1 "${MPIRUN[@]}" -np "$RANKS" "$UAMC" run "$CAMPAIGN" --trials "$TRIALS" --threads 1 -o "$D/mpi.h5" -q \
  2> "$D/stats.txt"
# The first job's statistics are the campaign's (a second job replays the worst_k trials).
awk '/^mpi: [0-9]+ ranks:/ { n++ } n == 1 && /^mpi:/' "$D/stats.txt"
# c0: the CPU time of rank 0's communication thread handling messages (receive, decode,
# write, answer requests) per trial; its wall time also counts waits for a core, which an
# oversubscribed machine makes large.
read -r c0_us c0_cpu_us < <(awk '/^mpi: [0-9]+ ranks:/ { n++ } n == 1 && /handling messages/ {
  for (i = 1; i <= NF; ++i) if ($i == "messages") { print $(i + 1), $(i + 4); exit } }' "$D/stats.txt")
[ -n "${c0_us:-}" ] || { echo "mpi_rank0_cost: no statistics in the output" >&2; cat "$D/stats.txt" >&2; exit 1; }
awk -v c0="$c0_us" -v cpu="$c0_cpu_us" -v t="$TRIAL_CPU" 'BEGIN {
  wsat = t / (cpu * 1e-6)
  printf "rank 0: %.1f us CPU per distributed trial handling messages (%.1f us wall) -> capacity %.0f trials/s\n", cpu, c0, 1e6 / cpu
  printf "trials of %.3f CPU-s: rank 0 saturates at %.0f workers; efficiency bound min(1, W_sat/W): ", t, wsat
  n = split("400 1000 4000 10000", w, " ")
  for (i = 1; i <= n; ++i) printf "%s%d: %.2f", (i > 1 ? ", " : ""), w[i], (wsat / w[i] < 1 ? wsat / w[i] : 1)
  printf "\n"
}'
if [ -x "$TOOL" ]; then
  "$UAMC" run "$CAMPAIGN" --trials "$TRIALS" --threads 2 -o "$D/single.h5" -q
  "$TOOL" compare "$D/single.h5" "$D/mpi.h5" && echo "the MPI file's trial records equal the single-process file's"
fi
