#!/usr/bin/env bash
# cmake/CheckLayers.cmake on copies of the source tree: clean as it is; each of an include that
# runs upward, one sideways (two folders of one level) and one stage's module included by another
# stage is refused, naming the file and the include.
# usage: test_layer_check.sh SOURCE_DIR
set -euo pipefail
source_dir=$1
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
check() { cmake -DSOURCE_DIR="$1" -P "$source_dir/cmake/CheckLayers.cmake" > "$scratch/out" 2>&1; }
fresh() {
  rm -rf "$scratch/tree" && mkdir -p "$scratch/tree"
  cp -r "$source_dir/common" "$source_dir/stages" "$scratch/tree/"
}
fresh
check "$scratch/tree" || { cat "$scratch/out"; echo "FAIL: the tree as it is was refused"; exit 1; }
refused() {  # FILE INCLUDE
  fresh
  echo "#include \"$2\"" >> "$scratch/tree/$1"
  if check "$scratch/tree"; then echo "FAIL: $1 including $2 was accepted"; exit 1; fi
  grep -q "$1: #include \"$2\"" "$scratch/out" ||
    { cat "$scratch/out"; echo "FAIL: the refusal does not name $1 and $2"; exit 1; }
}
refused common/optics/radiometry.cpp common/recon/measurement.h         # upward
refused common/recon/measurement.cpp common/bolometer/raw_frames.h      # sideways
refused common/stages/lens_mtf.cpp common/stages/mtf.h                  # another stage
echo "layer check: clean tree accepted, 3 bad includes refused"
