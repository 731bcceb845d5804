#!/bin/bash
# A campaign as one MPI job: the trials are distributed over the ranks (dynamically, so
# failed trials that end early do not leave ranks idle), each rank runs them with its
# OpenMP threads, and rank 0 writes the one result file. docs/CLUSTER.md.
#
#     sbatch docker/slurm/mpi.sbatch CAMPAIGN.yaml results.h5
#
# Needs the MPI build of uamc (cmake --preset mpi, or the container images of docker/),
# started by Slurm (srun, with the PMIx plug-in) or by OpenMPI's mpirun inside the
# allocation; the campaign and scenario files must be readable on every node, and the
# output directory writable by rank 0 (its node). One rank per node with every core as
# OpenMP threads is the usual layout: ranks exchange only small messages (a few hundred
# bytes per trial), so more ranks per node work as well.
#
# Resume: interrupted jobs (time limit, preemption, scancel: SIGTERM reaches rank 0, which
# stops handing out trials and closes the file) leave results.h5.part; the same command
# with --resume (used below, harmless on a fresh start) runs only the missing trials.
#
# Environment: UAMC (default `uamc`; e.g. UAMC="apptainer exec /path/uamc.sif uamc"),
# LAUNCH=mpirun to use mpirun instead of srun.
#SBATCH --job-name=uamc-mpi
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=04:00:00
#SBATCH --output=uamc-%x-%j.out
set -euo pipefail

campaign=${1:?usage: sbatch mpi.sbatch CAMPAIGN.yaml OUTPUT.h5}
output=${2:?usage: sbatch mpi.sbatch CAMPAIGN.yaml OUTPUT.h5}
UAMC=${UAMC:-uamc}
threads=${SLURM_CPUS_PER_TASK:-1}
export OMP_NUM_THREADS=$threads

if [ "${LAUNCH:-srun}" = mpirun ]; then
  # OpenMPI's mpirun reads the allocation from Slurm; one rank per node, unbound so the
  # rank's OpenMP threads can use all of its cores.
  exec mpirun --map-by ppr:1:node --bind-to none $UAMC run "$campaign" -o "$output" --threads "$threads" --resume
else
  exec srun --mpi=pmix --cpu-bind=none $UAMC run "$campaign" -o "$output" --threads "$threads" --resume
fi
