#!/usr/bin/env bash
# Runs a stage that splits into shards on Slurm, for `make SCHEDULER=slurm` (docs/cluster.md):
# one array task per shard that is missing or unusable (`sbatch --array --wait`), then the
# stage's own check (`--check-shards N`) names the shards that failed or never ran, those are
# resubmitted once, and the stage finishes here, on the submitting host: kirchhoff-sim merges its
# shards (`--merge N`); misalignment, whose shards fill the run's column cache, scores every
# perturbed camera (a run without --shard). Interrupted (INT, TERM, HUP), it cancels the array
# (scancel); a rerun submits only the shards not yet made.
# usage: slurm_array.sh STAGE CONFIG ARTIFACTS BIN
# Variables (make or environment): SHARDS (task count, default 16), TASK_CPUS (threads per
# task, default 2), TASK_MEM_MB and TASK_TIME_MIN (default: the stage's own estimate for one
# shard, `--print-resources`, with 25 % more memory and 3x the time), SLURM_ARGS (more sbatch
# arguments, e.g. "--partition=long --account=optics"), TASK_LAUNCHER (a command each array task
# runs the stage through, e.g. "apptainer exec lwir.sif"; the tests hold a shard with it).
set -euo pipefail
stage=$1
config=$(realpath "$2")
mkdir -p "$3"
artifacts=$(realpath "$3")
bin=$(realpath "$4")
executable=$bin/lwir-$stage
shards=${SHARDS:-16}
cpus=${TASK_CPUS:-2}
say() { echo "[slurm] $stage: $*" >&2; }
fail() { say "$*"; exit 1; }

for tool in sbatch squeue scancel; do
  command -v "$tool" > /dev/null || fail "SCHEDULER=slurm but '$tool' is not on PATH (install \
Slurm's client commands, or run without SCHEDULER=slurm)"
done
[[ $shards =~ ^[1-9][0-9]*$ ]] || { say "SHARDS=$shards is not a positive integer"; exit 2; }
[[ $cpus =~ ^[1-9][0-9]*$ ]] || { say "TASK_CPUS=$cpus is not a positive integer"; exit 2; }

# What one task needs, from the stage's estimate for one shard on $cpus threads.
resources=$("$executable" --config "$config" --print-resources --threads "$cpus" \
  --shard "0/$shards")
json_number() { grep -o "\"$1\":[0-9.e+]*" <<< "$resources" | cut -d: -f2 || true; }
if [ -z "${TASK_MEM_MB:-}" ]; then
  memory_bytes=$(json_number memory_bytes)
  TASK_MEM_MB=$(awk -v b="${memory_bytes:-4294967296}" 'BEGIN { printf "%d", b * 1.25 / 1048576 + 1 }')
fi
if [ -z "${TASK_TIME_MIN:-}" ]; then
  seconds=$(json_number seconds)
  TASK_TIME_MIN=$(awk -v s="${seconds:-3600}" 'BEGIN { m = int(s * 3 / 60) + 1; print (m < 5 ? 5 : m) }')
fi

logs=$artifacts/slurm
record=$artifacts/.slurm/$stage.job  # read by `make status` (pipelines/status.sh)
mkdir -p "$logs" "$(dirname "$record")"
job=""
sbatch_pid=""
cancel() {
  trap - INT TERM HUP
  if [ -n "$job" ]; then
    say "interrupted: cancelling job $job"
    scancel "$job" || true
  fi
  [ -n "$sbatch_pid" ] && kill "$sbatch_pid" 2> /dev/null || true
  rm -f "$record"
  exit 130
}
trap cancel INT TERM HUP

# The shards a merge could not use, as the stage itself judges them (missing, damaged, foreign).
unusable_shards() {
  "$executable" --config "$config" --artifacts "$artifacts" --check-shards "$shards" 2> "$logs/$stage-check.log" ||
    { cat "$logs/$stage-check.log" >&2; fail "checking the shards failed"; }
}

# Submits the array for the given shard indices and waits for it; sets $job.
submit() {
  local indices=$1 attempt=$2 output=$logs/$stage-sbatch.out
  : > "$output"
  # shellcheck disable=SC2086  # SLURM_ARGS is a list of arguments
  sbatch --parsable --wait --array="${indices// /,}" --job-name="lwir-$(basename "$artifacts")-$stage" \
    --cpus-per-task="$cpus" --mem="${TASK_MEM_MB}M" --time="$TASK_TIME_MIN" --chdir="$PWD" \
    --export=ALL --output="$logs/$stage-%A_%a.log" ${SLURM_ARGS:-} \
    --wrap "exec ${TASK_LAUNCHER:-} '$executable' --config '$config' --artifacts '$artifacts' --threads $cpus \
--shard \${SLURM_ARRAY_TASK_ID}/$shards" > "$output" 2> "$logs/$stage-sbatch.err" &
  sbatch_pid=$!
  job=""
  for _ in $(seq 1 600); do  # sbatch prints the job id once the array is accepted
    job=$(head -n 1 "$output" | cut -d';' -f1) || job=""
    [ -n "$job" ] && break
    kill -0 "$sbatch_pid" 2> /dev/null || break
    sleep 0.1
  done
  if [ -z "$job" ]; then
    wait "$sbatch_pid" || true
    cat "$logs/$stage-sbatch.err" >&2
    fail "sbatch refused the array (arguments: ${SLURM_ARGS:-none})"
  fi
  echo "$job $shards $attempt $(date +%s)" > "$record"
  echo "$job $stage shards=${indices// /,} attempt=$attempt" >> "$logs/submissions.log"
  say "submitted job $job: shards ${indices// /,} of $shards ($cpus CPUs, ${TASK_MEM_MB} MB, \
$TASK_TIME_MIN min each); logs in $logs"
  # sbatch --wait notices the end of the array only at its next poll (up to half a minute);
  # squeue knows at once, so the wait ends when the array has left the queue.
  while kill -0 "$sbatch_pid" 2> /dev/null; do
    if states=$(squeue -h -j "$job" -o %T 2> /dev/null) && [ -z "$states" ]; then
      kill "$sbatch_pid" 2> /dev/null || true
      break
    fi
    sleep 1
  done
  wait "$sbatch_pid" 2> /dev/null || true  # the shards themselves are judged below
  sbatch_pid=""
}

missing=$(unusable_shards)
if [ -z "$missing" ]; then
  say "all $shards shards already made"
else
  submit "$missing" 1
  missing=$(unusable_shards)
  if [ -n "$missing" ]; then
    say "shards ${missing// /,} of job $job failed or never ran (logs: \
$(for i in $missing; do printf '%s ' "$logs/$stage-${job}_$i.log"; done)); resubmitting them once"
    submit "$missing" 2
    missing=$(unusable_shards)
  fi
fi
rm -f "$record"
if [ -n "$missing" ]; then
  cat "$logs/$stage-check.log" >&2
  fail "shards ${missing// /,} of $shards still unusable after one resubmission (job $job); not merging"
fi
rm -f "$logs/$stage-sbatch.out"
case $stage in
  kirchhoff-sim)
    "$executable" --config "$config" --artifacts "$artifacts" --merge "$shards"
    # F.h5 records every shard's provenance; the shards are no longer needed.
    rm -f "$artifacts"/F.shard-*-of-"$shards".h5
    ;;
  *) exec "$executable" --config "$config" --artifacts "$artifacts" ;;
esac
