#!/usr/bin/env bash
# Seeds a run with another run's camera: hard links (or copies, across file systems) the seed
# run's ura.h5, mask.h5 and F.h5 with their stamps, and its column cache (a lens camera's columns
# of F) with the FFT wisdom they were computed with, into the new run's folder, so that a variant
# which changes only what lies downstream of F (the noise rule, a decoder) does not recompute F.
# Only when the two configs give the same ura, fzp-mask and kirchhoff-sim slices and the new run
# has no F.h5 of its own; otherwise it does nothing and says why. Every stage writes its artifact
# under a temporary name and renames it, so a stage of the new run never writes into a linked
# file of the seed.
# usage: seed_run.sh BIN CONFIG ARTIFACTS SEED_CONFIG SEED_ARTIFACTS
set -euo pipefail
bin=$1 config=$2 artifacts=$3 seed_config=$4 seed_artifacts=$5
if [ -e "$artifacts/F.h5" ]; then exit 0; fi
if [ ! -e "$seed_artifacts/F.h5" ] && [ ! -d "$seed_artifacts/column_cache" ]; then
  echo "[seed] $artifacts: $seed_artifacts has no F.h5 or column cache yet: the run computes its own" >&2
  exit 0
fi
slices() { "$bin/lwir-ura" --config "$1" --artifacts "$2" --print-slices | grep -E '^(ura|fzp-mask|kirchhoff-sim)	'; }
if [ "$(slices "$config" "$artifacts")" != "$(slices "$seed_config" "$seed_artifacts")" ]; then
  echo "[seed] $artifacts: $config and $seed_config differ upstream of F: not seeded" >&2
  exit 0
fi
mkdir -p "$artifacts/.stamps"
for stage_file in ura:ura.h5 fzp-mask:mask.h5 kirchhoff-sim:F.h5; do
  stage=${stage_file%%:*} file=${stage_file#*:}
  for path in "$file" ".stamps/$stage.slice" ".stamps/$stage.artifact"; do
    [ -e "$seed_artifacts/$path" ] || continue
    ln -f "$seed_artifacts/$path" "$artifacts/$path" 2> /dev/null ||
      cp -p "$seed_artifacts/$path" "$artifacts/$path"
  done
done
# The measured FFT plans the seed's columns were computed with: a column cache is keyed on them,
# and plans measured anew would differ in the last bits, so every cached column would be stale.
if [ -d "$seed_artifacts/fftw_wisdom" ] && [ ! -e "$artifacts/fftw_wisdom" ]; then
  cp -a "$seed_artifacts/fftw_wisdom" "$artifacts/fftw_wisdom"
fi
if [ -d "$seed_artifacts/column_cache" ] && [ ! -e "$artifacts/column_cache" ]; then
  cp -al "$seed_artifacts/column_cache" "$artifacts/column_cache" 2> /dev/null ||
    cp -a "$seed_artifacts/column_cache" "$artifacts/column_cache"
fi
echo "[seed] $artifacts: the camera (ura.h5, mask.h5, F.h5 or its column cache, the FFT wisdom) linked from $seed_artifacts"
