#!/usr/bin/env bash
# CI, the MPI part (called by .ci/run after the main build and tests): builds the `mpi`
# preset (Release, -DUAMC_WITH_MPI=ON, -Werror) and runs, in that build, the MPI test
# (ctest label `mpi`: mpirun -np 2 and -np 3 against the single-process file, MPI resume,
# MPI shards merged) and the campaign engine's suites, whose code paths the MPI build
# changes (test_campaign, test_merge), and the record messages' test (test_mpi_records).
# Only the targets those tests need are built.
set -euo pipefail
cd "$(dirname "$0")/.."

cmake --preset mpi -DUAMC_BUILD_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS=-Werror
cmake --build --preset mpi -j "$(nproc)" --target uamc uamc_results_tool test_campaign test_merge test_mpi_records
ctest --preset mpi -L mpi
ctest --preset mpi -R '^test_(campaign|merge|mpi_records):'
