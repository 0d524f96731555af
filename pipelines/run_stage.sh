#!/usr/bin/env bash
# Runs one stage of Makefile.pipeline under the run directory's lock (flock on <run>/.lock, the
# lock each stage binary also takes): a second make of the same run waits here with a message
# (or, with LWIR_NO_WAIT=1, exits 1), and once it has the lock it skips the stage when the other
# make has meanwhile brought the artifact up to date, so that a stage is computed once.
# usage: run_stage.sh RUN_DIR STAGE TARGET PREREQUISITE... -- COMMAND...
set -euo pipefail
run_dir=$1 stage=$2 target=$3
shift 3
prerequisites=()
while [ "$1" != -- ]; do prerequisites+=("$1"); shift; done
shift
mkdir -p "$run_dir"
lock=$run_dir/.lock
exec 9>>"$lock"
if ! flock -n 9; then
  holder=$(head -n 1 "$lock" 2>/dev/null || true)
  if [ "${LWIR_NO_WAIT:-0}" = 1 ]; then
    echo "[make] $stage: $run_dir is locked by ${holder:-another make or stage} (LWIR_NO_WAIT=1: not waiting)" >&2
    exit 1
  fi
  echo "[make] $stage: waiting for $lock (held by ${holder:-another make or stage})"
  flock 9
fi
echo "make $stage (pid $$)" > "$lock"
if [ -e "$target" ]; then
  stale=0
  for prerequisite in "${prerequisites[@]}"; do
    if [ "$prerequisite" -nt "$target" ]; then stale=1; fi
  done
  if [ $stale = 0 ]; then
    echo "[make] $stage: brought up to date by another make while this one waited"
    exit 0
  fi
fi
echo "[make] running $stage ($LWIR_CONFIG_NAME)"
LWIR_RUN_LOCK_HELD=$(realpath "$lock") exec "$@"
