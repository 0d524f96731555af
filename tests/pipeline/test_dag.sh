#!/usr/bin/env bash
# Drives Makefile.pipeline on a copy of the demo config and checks the DAG's promises:
#   - a second run does nothing;
#   - an edit that changes no slice (layout, key order, description) does nothing;
#   - editing a key of one stage reruns exactly that stage and its downstream;
#   - a rebuilt stage binary reruns that stage and its downstream;
#   - a malformed config fails before any artifact changes;
#   - `status` names stale stages and why; `clean` removes the run's artifacts;
#   - an artifact edited by hand makes its stage stale, and make reruns it and its downstream;
#   - two makes of one run at once compute each stage once and both succeed;
#   - KAIST_ROOT on the make command line reruns kaist-synth from that copy;
#   - `dag` draws each stage in its state (running, stale, up to date, never run);
#   - a noise variant seeded with the run's F (pipelines/seed_run.sh) reruns only from tikhonov.
# usage: test_dag.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$(cd "$1" && pwd)
build_dir=$(cd "$2" && pwd)
work=$(mktemp -d /tmp/lwir-dag-XXXXXX)
trap 'rm -rf "$work"' EXIT
config=$work/dagtest.json
artifacts=$work/artifacts
cp "$source_dir/configs/demo.json" "$config"
# A cheaper demo keeps the many reruns short (one spectral node, a smaller and shorter U* fit);
# the DAG's behaviour does not depend on it.
sed -i -e 's/"max_iterations": *[0-9]*/"max_iterations": 60/' -e 's/"nodes": *[0-9]*/"nodes": 1/' \
  -e 's/"training_scenes": *[0-9]*/"training_scenes": 32/' "$config"
pristine=$(cat "$config")

# One edit per stage: a sed expression that changes a key only that stage reads. A stage without
# an entry fails the test, so new stages must add one.
declare -A edit_for=(
  [ura]='s/"target_aspect": *[0-9.]*/"target_aspect": 1.45/'
  [fzp-mask]='s/"equalise_max_over_percentile": *[0-9.]*/"equalise_max_over_percentile": 1.3/'
  [kirchhoff-sim]='s/"checkpoint_interval_s": *[0-9.]*/"checkpoint_interval_s": 121/'
  [tikhonov]='s/"mu_points": *[0-9]*/"mu_points": 47/'
  [bfgs-fit]='s/"initial_alternations": *[0-9]*/"initial_alternations": 4/'
  [sensor-sim]='s/"flat_frames": *[0-9]*/"flat_frames": 15/'
  [reconstruct]='s/"batch": 64/"batch": 32/'
  [kaist-sample]='s/"frames_per_video": *[0-9]*/"frames_per_video": 2/'
  [kaist-synth]='s/"occluded_fraction": *[0-9.]*/"occluded_fraction": 0.65/'
  [mtf]='s/"patch_half_width": *[0-9]*/"patch_half_width": 4/'
)

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pipeline() {
  make --no-print-directory -C "$source_dir" -f Makefile.pipeline CONFIG="$config" ARTIFACTS="$artifacts" \
    BUILD_DIR="$build_dir" "$@"
}
ran_stages() { grep -o '^\[make\] running [^ ]*' | awk '{print $3}' | sort | tr '\n' ' '; }
snapshot() { for stage in "${stages[@]}"; do echo "$stage $(stat -c %y "${artifact_of[$stage]}")"; done; }

echo "== first run"
pipeline > "$work/log" 2>&1 || { cat "$work/log"; fail "first run failed"; exit 1; }
declare -A artifact_of upstream_of
stages=()
while read -r name artifact upstream; do
  stages+=("$name")
  artifact_of[$name]=$artifact
  upstream_of[$name]=$upstream
done < <(pipeline stages)
[ ${#stages[@]} -gt 0 ] || { fail "no stages listed"; exit 1; }
for stage in "${stages[@]}"; do
  [ -f "${artifact_of[$stage]}" ] || fail "$stage: ${artifact_of[$stage]} not created"
done
[ "$(ran_stages < "$work/log")" = "$(printf '%s\n' "${stages[@]}" | sort | tr '\n' ' ')" ] \
  || fail "first run did not run every stage: $(ran_stages < "$work/log")"

# The stage itself and everything that reads it, transitively.
affected_by() {
  local -A seen=([$1]=1)
  local changed=1
  while [ $changed = 1 ]; do
    changed=0
    for stage in "${stages[@]}"; do
      [ -n "${seen[$stage]:-}" ] && continue
      for up in ${upstream_of[$stage]}; do
        if [ -n "${seen[$up]:-}" ]; then seen[$stage]=1; changed=1; fi
      done
    done
  done
  printf '%s\n' "${!seen[@]}" | sort | tr '\n' ' '
}

echo "== no-op run"
before=$(snapshot)
pipeline > "$work/log" 2>&1
[ -z "$(ran_stages < "$work/log")" ] || fail "no-op run ran: $(ran_stages < "$work/log")"
[ "$(snapshot)" = "$before" ] || fail "no-op run changed artifacts"

echo "== two makes of one run at once: each stage computed once, both exit 0"
sed -i "${edit_for[kaist-sample]}" "$config"
pipeline > "$work/log.first" 2>&1 &
first=$!
pipeline > "$work/log.second" 2>&1 &
second=$!
first_status=0; wait $first || first_status=$?
second_status=0; wait $second || second_status=$?
if [ $first_status != 0 ] || [ $second_status != 0 ]; then
  cat "$work/log.first" "$work/log.second"; fail "concurrent makes exited $first_status and $second_status"
fi
ran=$(cat "$work/log.first" "$work/log.second" | ran_stages)
[ "$ran" = "$(affected_by kaist-sample)" ] \
  || fail "concurrent makes ran '$ran', expected each of '$(affected_by kaist-sample)' once"
pipeline > "$work/log" 2>&1
[ -z "$(ran_stages < "$work/log")" ] || fail "a make after the concurrent ones ran: $(ran_stages < "$work/log")"
echo "$pristine" > "$config"
pipeline > /dev/null 2>&1
before=$(snapshot)

echo "== status VERBOSE=1 shows the whole slices"
sed -i "${edit_for[reconstruct]}" "$config"
pipeline status VERBOSE=1 > "$work/status" 2>&1
grep -q '^reconstruct: stale: config slice was {"flat_field"' "$work/status" ||
  { cat "$work/status"; fail "status VERBOSE=1 does not show the slices"; }
echo "$pristine" > "$config"

echo "== make dag: each stage coloured by its state (running, stale with its reason, up to date, never run)"
sed -i -e "${edit_for[reconstruct]}" -e "${edit_for[mtf]}" "$config"
# reconstruct holds at its start, with the run's lock, until the test removes the file. That make
# has rewritten mtf's stamp too, so mtf's changed key must come from the slice mtf.h5 records.
LWIR_HOLD_AT_START=$work/hold-reconstruct pipeline reconstruct > "$work/log.held" 2>&1 &
held_make=$!
for _ in $(seq 6000); do [ -e "$work/hold-reconstruct" ] || ! kill -0 $held_make 2> /dev/null && break; sleep 0.1; done
[ -e "$work/hold-reconstruct" ] || { cat "$work/log.held"; fail "reconstruct never reached its hold point"; }
pipeline dag > "$work/log" 2>&1 || { cat "$work/log"; fail "make dag failed"; }
dot_file=$artifacts/dag/dag.dot
node() { grep "^  \"$1\" \[" "$dot_file"; }
node reconstruct | grep -q 'running.*fillcolor="#8ec5ff"' || fail "dag: reconstruct is not drawn running: $(node reconstruct)"
node mtf | grep -q 'stale\\nmtf.patch_half_width [0-9]* → 4.*fillcolor="#f9c97c"' ||
  fail "dag: mtf is not drawn stale with its key: $(node mtf)"
node ura | grep -q 'up to date", fillcolor="#b7e1a1"' || fail "dag: ura is not drawn up to date: $(node ura)"
grep -q '^  "fzp-mask" -> "kirchhoff-sim" \[label="mask.h5"\]' "$dot_file" || fail "dag: no edge fzp-mask -> kirchhoff-sim labelled mask.h5"
[ "$(grep -c -- ' -> ' "$dot_file")" -ge "${#stages[@]}" ] || fail "dag: too few edges"
[ "$(head -c 4 "$artifacts/dag/dag.png" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "dag.png is not a PNG"
grep -q '<svg' "$artifacts/dag/dag.svg" || fail "dag.svg is not an SVG"
rm -f "$work/hold-reconstruct"
wait $held_make || { cat "$work/log.held"; fail "the held make of reconstruct failed"; }
pipeline ARTIFACTS="$work/never-run" dag > "$work/log" 2>&1 || { cat "$work/log"; fail "make dag of an empty run failed"; }
[ "$(grep -c '\\nnever run", fillcolor="#dddddd"' "$work/never-run/dag/dag.dot")" = "${#stages[@]}" ] ||
  fail "dag of an empty run: not every stage drawn never run"
echo "$pristine" > "$config"
pipeline > /dev/null 2>&1
before=$(snapshot)

echo "== layout-only edit"
{ echo '{ "description": "reformatted copy",'; tail -c +2 "$config" | sed 's/^  */    /'; } > "$work/reformatted"
grep -v '"description": "Small' "$work/reformatted" > "$config" || true
pipeline > "$work/log" 2>&1 || { cat "$work/log"; fail "run after layout edit failed"; }
[ -z "$(ran_stages < "$work/log")" ] || fail "layout edit reran: $(ran_stages < "$work/log")"
[ "$(snapshot)" = "$before" ] || fail "layout edit changed artifacts"
echo "$pristine" > "$config"
pipeline > /dev/null 2>&1

# The edits accumulate (each changes a key no other edit touches), so no run is spent going back
# to the pristine config between them.
for stage in "${stages[@]}"; do
  echo "== edit a key of $stage"
  [ -n "${edit_for[$stage]:-}" ] || { fail "$stage: no edit in tests/pipeline/test_dag.sh"; continue; }
  previous=$(cat "$config")
  sed -i "${edit_for[$stage]}" "$config"
  [ "$(cat "$config")" != "$previous" ] || { fail "$stage: edit changed nothing"; continue; }
  pipeline status > "$work/status" 2>&1
  # Status names the key and both values, e.g. "reconstruct: stale: reconstruct.batch 64 → 32".
  key=$(sed 's/^s\/"\([a-z_]*\)".*/\1/' <<< "${edit_for[$stage]}")
  grep -q "^$stage: stale: [a-z_]*\.$key [^ ]* → [^ ]*$" "$work/status" ||
    { cat "$work/status"; fail "status does not name $stage's key $key with its old and new value"; }
  before=$(snapshot)
  pipeline > "$work/log" 2>&1 || { cat "$work/log"; fail "run after editing $stage failed"; }
  expected=$(affected_by "$stage")
  [ "$(ran_stages < "$work/log")" = "$expected" ] \
    || fail "editing $stage ran '$(ran_stages < "$work/log")', expected '$expected'"
  after=$(snapshot)
  for other in "${stages[@]}"; do
    if [[ " $expected " != *" $other "* ]] && \
       [ "$(grep "^$other " <<<"$before")" != "$(grep "^$other " <<<"$after")" ]; then
      fail "editing $stage changed the artifact of $other"
    fi
  done
  pipeline status > "$work/status" 2>&1
  grep -q "all stages up to date" "$work/status" || { cat "$work/status"; fail "status not clean after rerun"; }

  echo "== rebuilt binary of $stage"
  touch "$build_dir/bin/lwir-$stage"
  pipeline > "$work/log" 2>&1
  [ "$(ran_stages < "$work/log")" = "$expected" ] \
    || fail "rebuilt $stage ran '$(ran_stages < "$work/log")', expected '$expected'"
done

echo "== an artifact changed by hand makes its stage stale, and make repairs it"
printf 'x' >> "${artifact_of[tikhonov]}"
pipeline status > "$work/status" 2>&1
grep -q "^tikhonov: stale: ${artifact_of[tikhonov]} is not the file tikhonov last wrote" "$work/status" ||
  { cat "$work/status"; fail "status does not name the edited Fstar.h5"; }
pipeline > "$work/log" 2>&1 || { cat "$work/log"; fail "run after editing Fstar.h5 failed"; }
[ "$(ran_stages < "$work/log")" = "$(affected_by tikhonov)" ] ||
  fail "editing Fstar.h5 ran '$(ran_stages < "$work/log")', expected '$(affected_by tikhonov)'"
pipeline status > "$work/status" 2>&1
grep -q "all stages up to date" "$work/status" || { cat "$work/status"; fail "status not clean after the repair"; }

echo "== report: no stage reruns, every image loads"
pipeline report > "$work/log" 2>&1 || { cat "$work/log"; fail "report failed"; }
[ -z "$(ran_stages < "$work/log")" ] || fail "report reran: $(ran_stages < "$work/log")"
index=$artifacts/report/index.html
if [ -f "$index" ]; then
  images=$(grep -o '<img ' "$index" | wc -l)
  [ "$images" -ge 15 ] || fail "the report shows $images images, expected >= 15"
  grep -q "study-misalignment" "$index" || fail "the report does not say how to run the missing study"
  grep -q '<img src="dag.png"' "$index" || fail "the report does not show the DAG"
  grep -q "Radiometry and noise" "$index" && grep -q "raw frame (the uniform step" "$index" ||
    fail "the report has no radiometry section with the raw frame's NETD"
  status=0
  bash "$source_dir/tests/pipeline/check_report_images.sh" "$index" 15 || status=$?
  [ $status = 0 ] || [ $status = 77 ] || fail "images of the report do not load in the browser"
else
  fail "no $index"
fi

echo "== mtf-compare over this run"
mkdir -p "$work/runs" && ln -s "$artifacts" "$work/runs/dagtest"
printf '{"mtf_compare": {"runs": ["%s"], "artifacts_root": "%s"}}\n' "$config" "$work/runs" \
  > "$work/mtf-study.json"
if "$build_dir/bin/lwir-mtf-compare" --config "$work/mtf-study.json" --artifacts "$work/study" \
  > "$work/log" 2>&1; then
  for file in mtf_study.h5 mtf_study.json mtf_study.csv mtf_study.png mtf50_against_angle.png; do
    [ -f "$work/study/$file" ] || fail "mtf-compare did not write $file"
  done
  # One fzp run: the MURA and tuning claims need other designs (the uniformity verdict depends
  # on how many of the small demo camera's points measure).
  { grep -q 'needs an fzp and a mura run' "$work/study/mtf_study.json" &&
    grep -q 'needs an fzp and an fzp-untuned run' "$work/study/mtf_study.json"; } \
    || fail "mtf-compare claims: $(grep -A2 verdict "$work/study/mtf_study.json")"
  grep -q "^fzp,ustar,dagtest,horizontal,0," "$work/study/mtf_study.csv" || fail "mtf_study.csv rows"
else
  cat "$work/log"; fail "mtf-compare failed"
fi

echo "== KAIST_ROOT on the make command line is part of kaist-synth's slice"
shared_sample=$(cd "$source_dir/.." && pwd)/shared/kaist-sample
if [ -d "$shared_sample" ]; then
  kaist_sample=$work/kaist-sample  # a copy: one of its frames is replaced below
  cp -r "$shared_sample" "$kaist_sample"
  pipeline KAIST_ROOT="$kaist_sample" kaist-synth > "$work/log" 2>&1 || { cat "$work/log"; fail "make KAIST_ROOT=... kaist-synth failed"; }
  [ "$(ran_stages < "$work/log")" = "kaist-synth " ] || fail "KAIST_ROOT ran '$(ran_stages < "$work/log")', expected kaist-synth"
  crops=$(grep -o '[0-9]* crops,' "$work/log" | awk '{sum += $1} END {print sum + 0}')
  [ "$crops" = 18 ] || { cat "$work/log"; fail "kaist-synth from $kaist_sample made $crops crops, expected 18 (9 real pairs)"; }
  grep -q "$kaist_sample" "$artifacts/.stamps/kaist-synth.slice" || fail "the slice does not hold KAIST_ROOT"
  echo "== a KAIST frame replaced by another: kaist-synth is stale by content, and reruns alone"
  frames=($(find "$kaist_sample/images" -path '*lwir*' -type f | sort))
  cp "${frames[1]}" "${frames[0]}"
  KAIST_ROOT="$kaist_sample" pipeline status > "$work/status" 2>&1
  grep -q "^kaist-synth: stale: input file changed: ${frames[0]}" "$work/status" ||
    { cat "$work/status"; fail "status does not name the replaced frame"; }
  pipeline KAIST_ROOT="$kaist_sample" > "$work/log" 2>&1 || { cat "$work/log"; fail "make after replacing a frame failed"; }
  [ "$(ran_stages < "$work/log")" = "kaist-synth " ] || fail "the replaced frame ran '$(ran_stages < "$work/log")', expected kaist-synth"
  grep -q "rebuilding" "$work/log" || fail "kaist-synth resumed over a changed frame: $(grep kaist-synth "$work/log" | head -n 3)"
  KAIST_ROOT="$kaist_sample" pipeline status > "$work/status" 2>&1
  grep -q "all stages up to date" "$work/status" || { cat "$work/status"; fail "status not clean after the rerun"; }
  pipeline > "$work/log" 2>&1
  [ "$(ran_stages < "$work/log")" = "kaist-synth " ] || fail "without KAIST_ROOT ran '$(ran_stages < "$work/log")', expected kaist-synth"
else
  echo "SKIPPED: $shared_sample absent"
fi

echo "== malformed configs fail before any artifact changes"
before=$(snapshot)
for broken in '{"ura": {"q": 6, "target_aspect": 1.4}}' '{"ura": {"q": 25,' "$(sed 's/"ura": {/"ura": {"colour": 3,/' <<<"$pristine")"; do
  echo "$broken" > "$config"
  if pipeline > "$work/log" 2>&1; then fail "malformed config accepted: $broken"; fi
  grep -q "dagtest.json" "$work/log" || { cat "$work/log"; fail "error does not name the file"; }
  [ "$(snapshot)" = "$before" ] || fail "malformed config changed artifacts: $broken"
done
echo '{"ura": {"q": 6}}' > "$config"
pipeline > "$work/log" 2>&1 || true
grep -q "ura.q: 6 is not a prime power" "$work/log" || { cat "$work/log"; fail "error does not name ura.q"; }
echo "$pristine" > "$config"

echo "== an empty ARTIFACTS or CONFIG is refused before anything runs"
for empty in ARTIFACTS CONFIG; do
  if make --no-print-directory -C "$source_dir" -f Makefile.pipeline CONFIG="$config" \
    ARTIFACTS="$artifacts" BUILD_DIR="$build_dir" "$empty=" ura > "$work/log" 2>&1; then
    fail "make $empty= ura succeeded"
  fi
  grep -q "$empty is empty" "$work/log" || { cat "$work/log"; fail "make $empty= does not say why"; }
done
[ ! -e /.stamps ] || fail "make ARTIFACTS= made /.stamps"

echo "== a study writes where ARTIFACTS says"
pipeline -n ARTIFACTS="$work/studyout" study-design > "$work/log" 2>&1 || true
grep -q -- "lwir-design-study --config configs/studies/design.json --artifacts $work/studyout" "$work/log" ||
  { cat "$work/log"; fail "study-design ignores ARTIFACTS"; }

echo "== a noise variant seeded with the run's F reruns only the fits, and leaves the seed's files"
pipeline tikhonov > /dev/null 2>&1
variant=$work/variant.json
echo "{\"extends\": \"dagtest.json\", \"noise\": {\"model\": \"absolute\", \"relative_sigma\": null, \"absolute_sigma\": 0.5}}" > "$variant"
seed_before=$(stat -c '%i %s %Y' "$artifacts/F.h5" "$artifacts/Fstar.h5")
bash "$source_dir/pipelines/seed_run.sh" "$build_dir/bin" "$variant" "$work/variant-run" "$config" "$artifacts" > "$work/log" 2>&1 ||
  { cat "$work/log"; fail "seed_run.sh failed"; }
[ "$(stat -c %i "$work/variant-run/F.h5")" = "$(stat -c %i "$artifacts/F.h5")" ] || fail "the variant's F.h5 is not the seed's"
# The seed's measured FFT plans travel with its columns (a column cache is keyed on them).
[ -d "$artifacts/fftw_wisdom" ] || fail "the seed run has no fftw_wisdom/ to compare"
diff -r "$artifacts/fftw_wisdom" "$work/variant-run/fftw_wisdom" > /dev/null ||
  fail "the variant's FFT wisdom is not the seed's"
pipeline CONFIG="$variant" ARTIFACTS="$work/variant-run" tikhonov > "$work/log" 2>&1 || { cat "$work/log"; fail "the seeded variant's tikhonov failed"; }
[ "$(ran_stages < "$work/log")" = "tikhonov " ] || fail "the seeded variant ran '$(ran_stages < "$work/log")', expected tikhonov only"
grep -q "noise sigma 0.5 (absolute" "$work/log" || { cat "$work/log"; fail "the variant's tikhonov did not use the absolute sigma"; }
[ "$(stat -c '%i %s %Y' "$artifacts/F.h5" "$artifacts/Fstar.h5")" = "$seed_before" ] || fail "the variant changed the seed's files"
# A variant that differs upstream of F is not seeded.
echo "{\"extends\": \"dagtest.json\", \"geometry\": {\"mask_distance_um\": 800}}" > "$work/other.json"
bash "$source_dir/pipelines/seed_run.sh" "$build_dir/bin" "$work/other.json" "$work/other-run" "$config" "$artifacts" > "$work/log" 2>&1
[ ! -e "$work/other-run/F.h5" ] || fail "a variant of another gap was seeded with the run's F"
grep -q "differ upstream of F" "$work/log" || { cat "$work/log"; fail "seed_run.sh does not say why it did not seed"; }

echo "== no value reaches a shell"
# Command substitutions, backquotes, a ';', spaces, quotes and a newline through every path the
# Makefile takes and through a study's JSON paths: each is refused before anything runs. (A
# plain $(...) on make's command line is a make variable reference, expanded to nothing by make
# itself; $$ passes the dollar through.)
payloads=("x\$\$(touch $work/pwned)" "x\`touch $work/pwned\`" "x;touch $work/pwned" "a b" "x'y" "x\"y" $'a\nb')
for payload in "${payloads[@]}"; do
  for assignment in "CONFIG=$work/$payload.json" "ARTIFACTS=$work/$payload" "CAPTURES=$work/$payload"; do
    target=ura; [ "${assignment%%=*}" = CAPTURES ] && target=calibrate
    if make --no-print-directory -C "$source_dir" -f Makefile.pipeline BUILD_DIR="$build_dir" \
      CONFIG="$config" ARTIFACTS="$work/safe-run" "$assignment" $target > "$work/log" 2>&1; then
      fail "make with ${assignment%%=*} holding '$payload' exited 0"
    fi
    grep -q "holds" "$work/log" || { cat "$work/log"; fail "make with ${assignment%%=*} holding '$payload' did not say why it refused"; }
  done
done
study_dir=$(realpath --relative-to="$source_dir/configs/studies" "$work")
echo "{\"mtf_compare\": {\"runs\": [\"$config\"], \"artifacts_root\": \"$work/x\$(touch $work/pwned)\"}}" > "$work/study.json"
if make --no-print-directory -C "$source_dir" -f Makefile.pipeline BUILD_DIR="$build_dir" \
  MTF_STUDY="$study_dir/study" study-mtf > "$work/log" 2>&1; then fail "study-mtf with a command in artifacts_root exited 0"; fi
grep -q "artifacts_root" "$work/log" || { cat "$work/log"; fail "study-mtf did not name artifacts_root"; }
[ ! -e "$work/pwned" ] || fail "a value ran as shell code"
[ ! -e "$work/safe-run" ] || fail "a refused make created the run directory"
# A run whose file name holds a command, and a newline in a study's path: refused naming the
# key, before any run is touched.
cp "$config" "$work/r\`touch pwned\`.json"
echo "{\"mtf_compare\": {\"runs\": [\"$work/r\`touch pwned\`.json\"], \"artifacts_root\": \"$work/rr\"}}" > "$work/study.json"
if make --no-print-directory -C "$source_dir" -f Makefile.pipeline BUILD_DIR="$build_dir" \
  MTF_STUDY="$study_dir/study" study-mtf > "$work/log" 2>&1; then fail "study-mtf with a command in a run's name exited 0"; fi
grep -q "mtf_compare.runs.*holds" "$work/log" || { cat "$work/log"; fail "study-mtf did not name mtf_compare.runs"; }
echo "{\"mtf_compare\": {\"runs\": [\"$config\"], \"artifacts_root\": \"$work/a\\nb\"}}" > "$work/study.json"
if make --no-print-directory -C "$source_dir" -f Makefile.pipeline BUILD_DIR="$build_dir" \
  MTF_STUDY="$study_dir/study" study-mtf > "$work/log" 2>&1; then fail "study-mtf with a newline in artifacts_root exited 0"; fi
grep -q "artifacts_root.*control character" "$work/log" || { cat "$work/log"; fail "study-mtf did not refuse the newline naming artifacts_root"; }
[ ! -e "$work/pwned" ] && [ ! -e "$source_dir/pwned" ] && [ ! -e "$work/rr" ] && [ ! -e "$work/a" ] ||
  fail "a refused study ran something"
# The study's keys come from the resolved config: an artifacts_root inherited through `extends`
# (which a sed of the file could not see) is where the runs are made.
echo "{\"mtf_compare\": {\"runs\": [\"$config\"], \"artifacts_root\": \"$work/inherited\"}}" > "$work/study-base.json"
echo "{\"extends\": \"study-base.json\", \"mtf_compare\": {\"large_angle_deg\": 20}}" > "$work/study.json"
make -n --no-print-directory -C "$source_dir" -f Makefile.pipeline BUILD_DIR="$build_dir" \
  MTF_STUDY="$study_dir/study" ARTIFACTS="$work/inherited-study" study-mtf > "$work/log" 2>&1 || true
grep -q -- "--artifacts $work/inherited/dagtest" "$work/log" || { cat "$work/log"; fail "study-mtf did not make the run in the inherited artifacts_root"; }
grep -q -- "lwir-mtf-compare --config configs/studies/$study_dir/study.json --artifacts $work/inherited-study" "$work/log" ||
  { cat "$work/log"; fail "study-mtf -n did not print the study stage's command"; }
[ ! -e "$work/inherited-study" ] || fail "make -n study-mtf ran the study stage"

echo "== make calibrate takes calibrate.captures when CAPTURES is not given"
if pipeline calibrate > "$work/log" 2>&1; then fail "make calibrate without captures exited 0"; fi
grep -q "calibrate needs the captured frames" "$work/log" || { cat "$work/log"; fail "make calibrate without captures did not say what it needs"; }
echo "{\"extends\": \"dagtest.json\", \"calibrate\": {\"captures\": \"$work/no-such-captures\"}}" > "$work/calibrated.json"
if make --no-print-directory -C "$source_dir" -f Makefile.pipeline BUILD_DIR="$build_dir" \
  CONFIG="$work/calibrated.json" ARTIFACTS="$work/calibrated-run" calibrate > "$work/log" 2>&1; then
  fail "make calibrate with a missing calibrate.captures exited 0"
fi
grep -q "no-such-captures: not a folder" "$work/log" || { cat "$work/log"; fail "make calibrate ignored calibrate.captures"; }

echo "== status of a folder no stage has run in"
mkdir -p "$work/fresh-run"
pipeline ARTIFACTS="$work/fresh-run" status > "$work/log" 2>&1 || true
grep -q "never built" "$work/log" || { cat "$work/log"; fail "status of a fresh folder does not say never built"; }
! grep -q -i "no such file\|line [0-9]*:" "$work/log" || { cat "$work/log"; fail "status of a fresh folder prints a shell error"; }

echo "== clean refuses what is not one run's directory"
mkdir -p "$work/user-folder" "$work/root/run-a/.stamps"
echo "keep me" > "$work/user-folder/notes.txt"
echo "keep me" > "$work/root/run-a/F.h5"
clean_of() { make --no-print-directory -C "$source_dir" -f Makefile.pipeline BUILD_DIR="$build_dir" "$@" clean; }
# A folder of user files, the artifacts root (it holds runs), an empty run name.
if clean_of CONFIG="$config" ARTIFACTS="$work/user-folder" > "$work/log" 2>&1; then fail "clean of a user folder exited 0"; fi
if clean_of CONFIG="$config" ARTIFACTS="$work/root" > "$work/log" 2>&1; then fail "clean of the artifacts root exited 0"; fi
if clean_of CONFIG="$work/nothing/.json" ARTIFACTS="$work/root/" > "$work/log" 2>&1; then fail "clean with an empty run name exited 0"; fi
# A value that would run as shell code if it were pasted into a command line.
clean_of CONFIG="$config" ARTIFACTS="$work/root/run-a\`touch $work/pwned\`" > "$work/log" 2>&1 || true
[ -f "$work/user-folder/notes.txt" ] || fail "clean deleted a folder of user files"
[ -f "$work/root/run-a/F.h5" ] || fail "clean deleted the artifacts root or a run in it"
[ ! -e "$work/pwned" ] || fail "a value of ARTIFACTS ran as shell code in clean"
clean_of CONFIG="$config" ARTIFACTS="$work/root/run-a" > "$work/log" 2>&1 || { cat "$work/log"; fail "clean refused a run directory"; }
[ ! -e "$work/root/run-a" ] || fail "clean left a run directory"
[ -f "$work/user-folder/notes.txt" ] || fail "clean of one run touched another folder"

echo "== clean"
pipeline clean > /dev/null
[ ! -e "$artifacts" ] || fail "clean left $artifacts"

if [ $failures -gt 0 ]; then echo "$failures failure(s)"; exit 1; fi
echo "DAG behaves: ${#stages[@]} stage(s) checked"
