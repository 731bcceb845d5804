#!/usr/bin/env bash
# MPI engine test (ctest label `mpi`; needs -DUAMC_WITH_MPI=ON):
#   test_mpi.sh MPIRUN UAMC RESULTS_TOOL CAMPAIGN.yaml [TUNING.yaml [PAIRED.yaml]]
# 1. the single-process file of a small campaign (some trials fail early: unequal lengths);
# 2. mpirun -np 2 (one thread each) and -np 3 (oversubscribed) give the same trial records
#    and time series bit for bit; a paired campaign (several controllers) under mpirun -np 2
#    gives every controller's table of the single-process file bit for bit (when given);
# 3. an interrupted single-process file resumed under mpirun -np 2 equals it too;
# 4. SIGINT to mpirun mid-run leaves a consistent .part file that a resumed MPI run
#    completes to the single-process file;
#    shards run under mpirun, merged, equal it too;
# 5. uamc tune under mpirun -np 2 gives the single-process tuning's evaluations (when a
#    tuning file is given);
# 6. sequential stopping (--until) under mpirun stops where the single process does, with
#    the fixed-N run's file;
# 7. bad input under mpirun is reported once, exit code 2, nothing written.
set -euo pipefail
MPIRUN=$1 UAMC=$2 TOOL=$3 CAMPAIGN=$4 TUNE=${5:-} PAIRED=${6:-}
D=$(mktemp -d /tmp/uamc_mpi_test_XXXXXX)
trap 'rm -rf "$D"' EXIT
cd "$D"
# As root (CI, containers) OpenMPI needs --allow-run-as-root; --oversubscribe lets 3 ranks
# share 2 cores. No binding: the ranks' communication threads share cores with the compute.
MPI=("$MPIRUN" --allow-run-as-root --oversubscribe --bind-to none)
export OMPI_MCA_rmaps_base_oversubscribe=1

step() { echo "== $*"; }

step "single process"
"$UAMC" run "$CAMPAIGN" -o single.h5 --threads 2 -q

step "mpirun -np 2, one thread per rank"
UAMC_MPI_STATS=1 "${MPI[@]}" -np 2 "$UAMC" run "$CAMPAIGN" -o np2.h5 --threads 1 -q
"$TOOL" compare single.h5 np2.h5

step "mpirun -np 3, two threads per rank"
"${MPI[@]}" -np 3 "$UAMC" run "$CAMPAIGN" -o np3.h5 --threads 2 -q
"$TOOL" compare single.h5 np3.h5

if [ -n "$PAIRED" ]; then
  step "a paired campaign under mpirun -np 2: every controller's table of the single process"
  "$UAMC" run "$PAIRED" -o paired1.h5 --threads 2 -q
  "${MPI[@]}" -np 2 "$UAMC" run "$PAIRED" -o paired2.h5 --threads 1 -q
  "$TOOL" compare-controllers paired1.h5 paired2.h5
fi

step "interrupted single-process run resumed under mpirun -np 2"
"$TOOL" partial "$CAMPAIGN" resumed.h5
test -f resumed.h5.part
"${MPI[@]}" -np 2 "$UAMC" run "$CAMPAIGN" -o resumed.h5 --threads 1 -q --resume
test ! -e resumed.h5.part
"$TOOL" compare single.h5 resumed.h5

step "SIGINT to mpirun: rank 0 stops handing out trials and closes the file; resume completes it"
"$UAMC" run "$CAMPAIGN" --trials 160 -o long1.h5 --threads 2 -q
"${MPI[@]}" -np 2 "$UAMC" run "$CAMPAIGN" --trials 160 -o long2.h5 --threads 1 -q > int.out 2> int.err &
pid=$!
for _ in $(seq 1 200); do [ -e long2.h5.part ] && break; sleep 0.05; done
sleep 1
kill -INT "$pid" 2> /dev/null || true
set +e
wait "$pid"
code=$?
set -e
cat int.out
if [ -e long2.h5.part ]; then
  test "$code" -ne 0 || { echo "an interrupted run exited with 0"; exit 1; }
  grep -q "Resume with" int.err || { echo "no resume hint after SIGINT"; cat int.err; exit 1; }
  "${MPI[@]}" -np 2 "$UAMC" run "$CAMPAIGN" --trials 160 -o long2.h5 --threads 1 -q --resume
else
  echo "(the run finished before the signal arrived)"
fi
"$TOOL" compare long1.h5 long2.h5

step "shards under mpirun, merged"
"${MPI[@]}" -np 2 "$UAMC" run "$CAMPAIGN" --shard 0/2 -o part-0.h5 --threads 1 -q
"${MPI[@]}" -np 2 "$UAMC" run "$CAMPAIGN" --shard 1/2 -o part-1.h5 --threads 1 -q
"$UAMC" merge part-*.h5 -o merged.h5 --threads 2
"$TOOL" compare single.h5 merged.h5

if [ -n "$TUNE" ]; then
  step "uamc tune under mpirun -np 2: the same evaluations and held-out records"
  "$UAMC" tune "$TUNE" -o tune1.h5 --threads 2 -q > tune1.out
  "${MPI[@]}" -np 2 "$UAMC" tune "$TUNE" -o tune2.h5 --threads 1 -q > tune2.out
  "$TOOL" compare-tune tune1.h5 tune2.h5
fi

step "sequential stopping (--until) under mpirun -np 2: the single-process stopping point and file, the fixed-N run's"
sed -e 's/^design: .*/design: random/' -e "s|^scenario: |scenario: $(dirname "$CAMPAIGN")/|" "$CAMPAIGN" > seq.yaml
UNTIL=(--until 'upper95(failure_rate) < 0.6' --check-every 6)
"$UAMC" run seq.yaml -o seq1.h5 --threads 2 -q "${UNTIL[@]}" > seq1.out
cat seq1.out
n=$(sed -n -e 's/^stopped at \([0-9]*\) trials.*/\1/p' -e 's/^reached the maximum, \([0-9]*\) trials.*/\1/p' seq1.out)
test -n "$n" || { echo "no stopping point in the output"; exit 1; }
"$UAMC" run seq.yaml -o seqfixed.h5 --trials "$n" --threads 2 -q
"$TOOL" compare seqfixed.h5 seq1.h5
"${MPI[@]}" -np 2 "$UAMC" run seq.yaml -o seq2.h5 --threads 1 -q "${UNTIL[@]}"
"$TOOL" compare seqfixed.h5 seq2.h5

step "bad input under mpirun: one report, exit code 2, no output"
printf 'name: bad\nscenario: nowhere.yaml\ntrials: 4\n' > bad.yaml
set +e
"${MPI[@]}" -np 2 "$UAMC" run bad.yaml -o bad.h5 -q > bad.out 2> bad.err
code=$?
set -e
cat bad.err
test "$code" -eq 2 || { echo "expected exit code 2, got $code"; exit 1; }
test ! -e bad.h5 && test ! -e bad.h5.part
n=$(grep -c "nowhere.yaml" bad.err || true)
test "$n" -eq 1 || { echo "expected the error once, got it $n times"; exit 1; }

step "an existing output is refused under mpirun"
set +e
"${MPI[@]}" -np 2 "$UAMC" run "$CAMPAIGN" -o np2.h5 -q 2> exists.err
code=$?
set -e
test "$code" -eq 2 || { echo "expected exit code 2, got $code"; cat exists.err; exit 1; }
"$TOOL" compare single.h5 np2.h5
echo "all MPI checks passed"
