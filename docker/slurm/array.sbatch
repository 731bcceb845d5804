#!/bin/bash
# A campaign as a Slurm job array: one array task per shard (`uamc run --shard I/N`), then a
# merge job that starts when every shard has succeeded (`uamc merge`). docs/CLUSTER.md.
#
# Submit from a login node (this script submits itself twice):
#     bash docker/slurm/array.sbatch CAMPAIGN.yaml N OUTDIR
#   -> sbatch --array=0-(N-1)  this script shard CAMPAIGN N OUTDIR   (the shards)
#   -> sbatch --dependency=afterok:<array job>  this script merge CAMPAIGN N OUTDIR
# Results: OUTDIR/part-I.h5 for each shard, OUTDIR/results.h5 merged (bit-identical in its
# trial records to `uamc run CAMPAIGN -o results.h5` on one machine).
#
# Environment: UAMC, the command that runs uamc (default `uamc`; with a container, e.g.
# UAMC="apptainer run /path/uamc.sif"), exported to the jobs. Adjust the #SBATCH lines to
# your cluster (partition, account, time); each task uses --cpus-per-task OpenMP threads.
#
# Preemption and time limits: Slurm sends SIGTERM, uamc closes the shard file cleanly
# (kill -9 leaves it consistent too), and every task runs with --resume, so a requeued or
# resubmitted task (`sbatch --array=I ... shard ...`) runs only the trials still missing.
# If a shard fails, the merge job is never started (afterok); resubmit the failed indices
# and then the merge job, or run `uamc merge` by hand: it names missing or incomplete shards.
#SBATCH --job-name=uamc-campaign
#SBATCH --cpus-per-task=8
#SBATCH --mem-per-cpu=1G
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=uamc-%x-%A_%a.out
set -euo pipefail

UAMC=${UAMC:-uamc}
mode=${1:?usage: bash array.sbatch CAMPAIGN.yaml N OUTDIR}

if [ -z "${SLURM_JOB_ID:-}" ]; then
  # On the login node: submit the array and the dependent merge.
  campaign=$1 n=${2:?number of shards} out=${3:-results}
  mkdir -p "$out"
  self=$(realpath "$0")
  array=$(sbatch --parsable --array=0-$((n - 1)) --export=ALL,UAMC="$UAMC" \
                 "$self" shard "$campaign" "$n" "$out")
  array=${array%%;*}
  merge=$(sbatch --parsable --dependency=afterok:"$array" --job-name=uamc-merge --cpus-per-task=2 \
                 --export=ALL,UAMC="$UAMC" "$self" merge "$campaign" "$n" "$out")
  echo "submitted shards as array job $array (0-$((n - 1))) and the merge as job $merge"
  echo "results: $out/part-I.h5, then $out/results.h5"
  exit 0
fi

campaign=${2:?} n=${3:?} out=${4:?}
threads=${SLURM_CPUS_PER_TASK:-1}
case $mode in
  shard)
    i=${SLURM_ARRAY_TASK_ID:?run as an array task}
    # --resume: start the shard, or complete it after a preemption or a requeue.
    exec $UAMC run "$campaign" --shard "$i/$n" -o "$out/part-$i.h5" --threads "$threads" --resume
    ;;
  merge)
    parts=()
    for ((i = 0; i < n; i++)); do parts+=("$out/part-$i.h5"); done
    # Refuses (and names) missing, incomplete, overlapping or foreign shards.
    exec $UAMC merge "${parts[@]}" -o "$out/results.h5" --threads "$threads"
    ;;
  *)
    echo "array.sbatch: unknown mode '$mode' (shard or merge)" >&2
    exit 2
    ;;
esac
