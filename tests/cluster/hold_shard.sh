#!/usr/bin/env bash
# The test's TASK_LAUNCHER (pipelines/slurm_array.sh): holds one array task at its start until the
# test releases or cancels it, so that the test acts on a task that is running, whatever the
# machine's speed. A task of shard I holds once: when $LWIR_HOLD_DIR/hold-I exists, the task
# renames it to held-I (the test's signal that shard I is running) and waits until the test
# removes held-I; a resubmitted shard I finds no hold-I and runs straight away.
# usage: hold_shard.sh EXECUTABLE ARGS... (with --shard I/N among the ARGS)
set -euo pipefail
shard=""
previous=""
for argument in "$@"; do
  [ "$previous" = --shard ] && shard=${argument%%/*}
  previous=$argument
done
hold_dir=${LWIR_HOLD_DIR:-}
if [ -n "$shard" ] && [ -n "$hold_dir" ] && mv "$hold_dir/hold-$shard" "$hold_dir/held-$shard" 2> /dev/null; then
  echo "hold_shard: shard $shard held until $hold_dir/held-$shard is removed" >&2
  while [ -e "$hold_dir/held-$shard" ]; do sleep 0.2; done
fi
exec "$@"
