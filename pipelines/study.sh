#!/usr/bin/env bash
# A study over several runs (pipelines/studies.mk: study-mtf, study-design): brings each run up
# to what the study reads, by the same DAG, then runs the study stage. Every value of a config
# comes from a stage binary (--print-value, --print-base: the `extends` chain resolved, the
# whole file validated, defaults applied) and stays in quoted shell variables, so nothing read
# from JSON is pasted into a command line; every path is first refused the way make refuses its
# own (Makefile.pipeline, lwir_check_path), naming the study key, before any run is touched.
# usage: study.sh mtf|design MAKE LWIR_HOME BIN STUDY_CONFIG OUTPUT [SCHEDULER]
set -euo pipefail
kind=$1 make_command=$2 home=$3 bin=$4 study=$5 output=$6 scheduler=${7:-}
case $kind in
  mtf) section=mtf_compare stage=mtf-compare ;;
  design) section=design_study stage=design-study ;;
  *) echo "study.sh: unknown study kind '$kind'" >&2; exit 2 ;;
esac
pipeline() { "$make_command" -f "$home/Makefile.pipeline" "$@"; }
# Under `make -n` (its flags in MAKEFLAGS' first word) the runs' makes print what they would do
# and the study stage's command is printed, not run.
flags=${MAKEFLAGS:-}
flags=${flags%% *}
dry_run=$([[ $flags != -* && $flags == *n* ]] && echo yes || true)
value() { "$bin/lwir-$stage" --config "$study" --print-value "$1"; }

root=$(value "$section.artifacts_root")
mapfile -t listed < <(value "$section.runs")
# A run that does not exist is skipped here and reported by the study stage, which reads the
# list itself.
runs=()
for run in "${listed[@]}"; do [ -f "$run" ] && runs+=("$run"); done
check() { pipeline --no-print-directory check-path LWIR_CHECK_WHAT="$1" LWIR_CHECK_VALUE="$2"; }
check "$study: $section.artifacts_root" "$root"
for run in "${runs[@]}"; do check "$study: $section.runs" "$run"; done

for run in "${runs[@]}"; do
  name=$(basename "$run" .json)
  if [ "$kind" = mtf ]; then
    # With mtf_compare.mtf the study measures every run itself: each run up to its U* fit, a
    # one-aperture camera (lens, pinhole: ura.family "single") up to its mask only.
    measures=$(value "$section.mtf")
    family=$("$bin/lwir-ura" --config "$run" --print-value ura.family)
    if [ "$family" = single ]; then target=$([ -n "$measures" ] && echo fzp-mask || echo lens-mtf)
    else target=$([ -n "$measures" ] && echo bfgs-fit || echo mtf); fi
  else
    target=$([ "$(value "$section.compare_full_f")" = true ] && echo mtf || echo fzp-mask)
  fi
  # A run that extends another (a noise variant) starts from that run's F or column cache when
  # the two agree upstream of F (the base run must have been brought up to date first).
  base=$("$bin/lwir-ura" --config "$run" --print-base)
  if [ -n "$base" ]; then
    bash "$home/pipelines/seed_run.sh" "$bin" "$run" "$root/$name" "$base" \
      "$root/$(basename "$base" .json)"
  fi
  pipeline CONFIG="$run" ARTIFACTS="$root/$name" "$target"
done

if [ "$scheduler" = slurm ]; then
  command=(bash "$home/pipelines/slurm_array.sh" "$stage" "$study" "$output" "$bin")
else
  command=("$bin/lwir-$stage" --config "$study" --artifacts "$output")
fi
if [ -n "$dry_run" ]; then echo "${command[*]}"; else "${command[@]}"; fi
