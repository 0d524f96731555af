#!/usr/bin/env bash
# Convergence of F on the demo camera: mask raster pitch, period (band limit), spectral nodes and
# sensor sampling, each against a finer reference. Prints relative differences of F.
# usage: bench/convergence_study.sh [BUILD_DIR=build]   (several minutes on 2 cores)
set -euo pipefail
build=${1:-build}
work=$(mktemp -d /tmp/lwir-convergence-XXXXXX)
trap 'rm -rf "$work"' EXIT
base=configs/demo.json
run() {  # run NAME SED-EXPRESSION...: the pipeline up to kirchhoff-sim on an edited demo config
  local name=$1; shift
  local config=$work/$name.json
  cp "$base" "$config"
  for expression in "$@"; do sed -i "$expression" "$config"; done
  for stage in ura fzp-mask kirchhoff-sim; do
    LWIR_PROGRESS=off "$build/bin/lwir-$stage" --config "$config" --artifacts "$work/$name" 2>/dev/null
  done
}
compare() { echo "$1: $("$build/bench/tools/lwir-f-compare" "$work/$2/F.h5" "$work/$3/F.h5")"; }

run reference
run raster_half 's/"raster_pitch_um": *[0-9.]*/"raster_pitch_um": 0.5/'
compare "mask raster 1 um vs 0.5 um" reference raster_half
run band_wide 's/"band_taper_deg": *[0-9.]*/"band_taper_deg": 5, "band_limit_deg": 80/'
compare "band 72 deg (period 4.9 mm) vs 80 deg (period 7.5 mm)" reference band_wide
run nodes_5 's/"nodes": *[0-9]*/"nodes": 5/'
run nodes_9 's/"nodes": *[0-9]*/"nodes": 9/'
compare "3 spectral nodes vs 9" reference nodes_9
compare "5 spectral nodes vs 9" nodes_5 nodes_9
run sampling_fine 's/"max_sample_pitch_wavelengths": *[0-9.]*/"max_sample_pitch_wavelengths": 0.3/'
compare "sampling lambda/2 vs 0.3 lambda" reference sampling_fine
