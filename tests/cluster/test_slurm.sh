#!/usr/bin/env bash
# The cluster path (docs/cluster.md) against a real one-node Slurm started here
# (tests/cluster/local_slurm.sh): the demo camera's kirchhoff-sim through
# `make SCHEDULER=slurm SHARDS=4`, and
#   - F.h5's /F is bit-identical to a local run's;
#   - `make status` shows the stage running on Slurm with its job id;
#   - an array task cancelled mid-run (scancel JOB_2) is named after the array, resubmitted once,
#     and the merged F is still the same;
# The tasks run through tests/cluster/hold_shard.sh (TASK_LAUNCHER), which holds a chosen shard
# until the test has acted on it: no check depends on how fast the machine, the build or
# `make status` is; the waits below only bound how long a failure takes to report.
#   - editing a key that only a downstream stage reads resubmits nothing;
#   - interrupting make cancels the array, and the rerun submits only the shards not yet made;
#   - the misalignment study's perturbed cameras run as an array and score as a local run does;
#   - every daemon started is stopped by its pid, also when a check fails.
# Without root or without the packages it prints why and LWIR-SKIPPED: (ctest: skipped).
# usage: test_slurm.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$(cd "$1" && pwd)
build_dir=$(cd "$2" && pwd)
source "$source_dir/tests/cluster/local_slurm.sh"
work=$(mktemp -d /tmp/lwir-slurm-test-XXXXXX)
chmod 755 "$work"  # munged wants every directory above its socket searchable by all
make_pid=""
cleanup() {
  # A make started in its own process group (start_slurm_make) would outlive the test.
  [ -n "$make_pid" ] && kill -TERM -- "-$make_pid" 2> /dev/null || true
  slurm_stop
  if [ -n "${LWIR_KEEP_WORK:-}" ]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT

for tool in slurmctld munged; do
  if ! command -v "$tool" > /dev/null && [ "$(id -u)" = 0 ]; then  # as `make test`'s set-up does
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge \
      > "$work/apt.log" 2>&1 || true
  fi
done
if ! slurm_start "$work/cluster"; then
  echo "LWIR-SKIPPED: no local Slurm cluster: $slurm_unavailable"
  exit 0
fi
echo "== Slurm up: $(sinfo -h -o '%P %D %c %T')"

failures=0
fail() { echo "FAIL ($(date +%T)): $*"; failures=$((failures + 1)); }
config=$work/slurmtest.json
cp "$source_dir/configs/demo.json" "$config"
# Fewer L-BFGS iterations keep the U* fits of the misalignment phase short (as in tests/pipeline).
sed -i 's/"max_iterations": *[0-9]*/"max_iterations": 200/' "$config"
hash_of() { "$build_dir/bin/lwir-test-dataset-sha256" "$1" /F; }
make_run() {  # make_run ARTIFACTS ARGS...: the pipeline's make on this test's config
  local artifacts=$1
  shift
  make --no-print-directory -C "$source_dir" -f Makefile.pipeline CONFIG="$config" \
    ARTIFACTS="$artifacts" BUILD_DIR="$build_dir" "$@"
}
slurm_make() { make_run "$work/slurm" SCHEDULER=slurm SHARDS=4 TASK_CPUS=1 "$@"; }
# Starts the Slurm make of kirchhoff-sim in its own process group; sets $make_pid.
start_slurm_make() {
  # A background job of a script starts with SIGINT ignored; a terminal's make does not.
  env --default-signal=INT setsid make --no-print-directory -C "$source_dir" -f Makefile.pipeline CONFIG="$config" \
    ARTIFACTS="$work/slurm" BUILD_DIR="$build_dir" SCHEDULER=slurm SHARDS=4 TASK_CPUS=1 \
    kirchhoff-sim > "$1" 2>&1 &
  make_pid=$!
}
job_record=$work/slurm/.slurm/kirchhoff-sim.job
hold=$work/hold
mkdir -p "$hold"
export LWIR_HOLD_DIR=$hold TASK_LAUNCHER="bash $source_dir/tests/cluster/hold_shard.sh"
held() { [ -e "$hold/held-$1" ]; }  # shard $1's task is running, held by hold_shard.sh
wait_for() {  # wait_for SECONDS COMMAND...: polls every 0.2 s
  local deadline=$((SECONDS + $1))
  shift
  until "$@"; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.2
  done
}
submitted_job() { [ -s "$job_record" ] && read -r job _ < "$job_record" && [ -n "$job" ]; }
task_running() { squeue -h -j "$job" -o '%i %T' 2> /dev/null | grep -q "^${job}_$1 RUNNING"; }
queue_empty() { [ -z "$(squeue -h -j "$1" 2> /dev/null)" ]; }
submissions() { cat "$work/slurm/slurm/submissions.log" 2> /dev/null | wc -l; }

echo "== local run"
start=$SECONDS
make_run "$work/local" kirchhoff-sim > "$work/local.log" 2>&1 || { cat "$work/local.log"; fail "local run failed"; exit 1; }
echo "local kirchhoff-sim (with ura, fzp-mask): $((SECONDS - start)) s"
local_hash=$(hash_of "$work/local/F.h5")
# The same measured FFT plans as the local run (docs/simulation.md): only then the same bits.
make_run "$work/slurm" fzp-mask > "$work/mask.log" 2>&1 || { cat "$work/mask.log"; fail "fzp-mask failed"; exit 1; }
cp -r "$work/local/fftw_wisdom" "$work/slurm/"

echo "== Slurm run, one task cancelled mid-run"
start=$SECONDS
touch "$hold/hold-2"  # task 2 waits at its start until it is cancelled below
start_slurm_make "$work/slurm1.log"
wait_for 600 submitted_job || fail "no job submitted within 600 s: $(cat "$work/slurm1.log")"
if wait_for 600 held 2; then
  # The array cannot leave the queue while task 2 is held, so status must show it.
  status=$(make_run "$work/slurm" status 2>&1 || true)
  grep -q "^kirchhoff-sim: running on Slurm: job $job" <<< "$status" || fail "status does not show job $job: $status"
  task_running 2 || fail "task ${job}_2 is held but squeue does not list it running: $(squeue)"
  scancel "${job}_2"
  echo "cancelled task ${job}_2 (held since it started)"
else
  fail "task ${job}_2 never started: $(squeue)"
fi
wait "$make_pid" || { cat "$work/slurm1.log"; fail "the Slurm make failed"; }
echo "Slurm kirchhoff-sim (4 tasks, one resubmitted): $((SECONDS - start)) s"
grep -q "shards 2 of job $job failed or never ran" "$work/slurm1.log" ||
  fail "the cancelled shard 2 was not named: $(grep slurm "$work/slurm1.log")"
[ "$(submissions)" = 2 ] || fail "expected 2 submissions (array + one resubmission), got $(submissions)"
tail -n 1 "$work/slurm/slurm/submissions.log" | grep -q "shards=2 attempt=2" ||
  fail "the resubmission was not of shard 2 alone: $(tail -n 1 "$work/slurm/slurm/submissions.log")"
[ "$(hash_of "$work/slurm/F.h5")" = "$local_hash" ] || fail "Slurm F differs from the local F"
ls "$work/slurm"/F.shard-* > /dev/null 2>&1 && fail "shards left after the merge"
[ -e "$job_record" ] && fail "job record left after the run"

echo "== downstream edit"
slurm_make tikhonov > "$work/tikhonov1.log" 2>&1 || { cat "$work/tikhonov1.log"; fail "tikhonov failed"; }
before=$(submissions)
sed -i 's/"mu_points": *[0-9]*/"mu_points": 45/' "$config"
slurm_make tikhonov > "$work/tikhonov2.log" 2>&1 || { cat "$work/tikhonov2.log"; fail "tikhonov rerun failed"; }
grep -q '^\[make\] running tikhonov' "$work/tikhonov2.log" || fail "the edited tikhonov did not rerun"
grep -q 'running kirchhoff-sim\|\[slurm\]' "$work/tikhonov2.log" && fail "kirchhoff-sim reran: $(cat "$work/tikhonov2.log")"
[ "$(submissions)" = "$before" ] || fail "a downstream edit resubmitted to Slurm"

echo "== interrupted make ($(date +%T))"
rm "$work/slurm/F.h5"
touch "$hold/hold-3"  # the array stays in the queue until the interrupt cancels it
start_slurm_make "$work/slurm2.log"
wait_for 600 submitted_job || fail "no job submitted within 600 s: $(cat "$work/slurm2.log")"
first_job=$job
wait_for 600 held 3 || fail "task ${job}_3 never started: $(squeue)"
wait_for 600 test -e "$work/slurm/F.shard-0-of-4.h5" || fail "shard 0 never finished"
finished=$(ls "$work/slurm"/F.shard-*-of-4.h5 | sed 's/.*shard-\([0-9]*\)-of-4.h5/\1/' | sort | tr '\n' ' ')
kill -INT -- "-$make_pid"
wait "$make_pid" && fail "the interrupted make exited 0"
wait_for 120 queue_empty "$first_job" || fail "job $first_job still queued after the interrupt: $(squeue)"
grep -q "cancelling job $first_job" "$work/slurm2.log" || fail "no cancel message: $(cat "$work/slurm2.log")"
echo "finished before the interrupt: $finished"
before=$(submissions)
slurm_make kirchhoff-sim > "$work/slurm3.log" 2>&1 || { cat "$work/slurm3.log"; fail "the rerun failed"; }
if [ "$(submissions)" -gt "$before" ]; then
  resubmitted=$(tail -n 1 "$work/slurm/slurm/submissions.log" | sed 's/.*shards=\([0-9,]*\).*/\1/' | tr ',' ' ')
  echo "the rerun submitted shards $resubmitted"
  for shard in $finished; do
    grep -qw "$shard" <<< "$resubmitted" && fail "finished shard $shard was resubmitted ($resubmitted)"
  done
fi
[ "$(hash_of "$work/slurm/F.h5")" = "$local_hash" ] || fail "F after the interrupted run differs"

echo "== misalignment study: perturbed cameras as an array"
# Three perturbed cameras (one per parameter) of a 12 x 9 lace keep it short; one task each.
sed -i -e 's/"offsets_um": \[[^]]*\]/"offsets_um": [0, 50]/' \
  -e 's/"tolerance_level": *\([0-9.]*\)/"tolerance_level": \1, "target_cells": [12, 9]/' \
  -e 's/"gap_changes_um": \[[^]]*\]/"gap_changes_um": [0, 100]/' \
  -e 's/"rolls_deg": \[[^]]*\]/"rolls_deg": [0, 1]/' "$config"
before=$(submissions)
make_run "$work/slurm" SCHEDULER=slurm SHARDS=3 TASK_CPUS=1 study-misalignment > "$work/mis-slurm.log" 2>&1 ||
  { cat "$work/mis-slurm.log"; fail "the Slurm misalignment study failed"; }
[ "$(submissions)" = $((before + 1)) ] || fail "expected one misalignment array, got $(($(submissions) - before))"
tail -n 1 "$work/slurm/slurm/submissions.log" | grep -q "misalignment shards=0,1,2 attempt=1" ||
  fail "misalignment array: $(tail -n 1 "$work/slurm/slurm/submissions.log")"
grep -q "0 columns simulated" "$work/mis-slurm.log" ||
  fail "the scoring run simulated columns the array should have cached: $(grep 'columns simulated' "$work/mis-slurm.log")"
# The perturbed cameras' FFT plans were measured for the Slurm run; the same plans give the same
# bits (docs/simulation.md).
cp -n "$work/slurm/fftw_wisdom/"* "$work/local/fftw_wisdom/"
make_run "$work/local" study-misalignment > "$work/mis-local.log" 2>&1 ||
  { cat "$work/mis-local.log"; fail "the local misalignment study failed"; }
# The columns are the same bits (one FFT wisdom) and the U* operator plans by estimate, so the
# scores are the same bytes.
cmp -s "$work/slurm/misalignment.json" "$work/local/misalignment.json" ||
  fail "misalignment.json differs from the local run's: $(diff "$work/slurm/misalignment.json" \
    "$work/local/misalignment.json" | head -n 5)"

echo "== $failures failure(s)"
[ $failures = 0 ]
