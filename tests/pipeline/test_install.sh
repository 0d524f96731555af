#!/usr/bin/env bash
# `cmake --install` and a pipeline run from the installed prefix (docs/cluster.md):
#   - the prefix holds every stage executable, Makefile.pipeline, its scripts, configs and DAG;
#   - make -f <prefix>/share/lensless-lwir/Makefile.pipeline runs the stages of the prefix in the
#     working directory, compiles nothing, and a second make does nothing;
#   - status works there; `test` is refused; the prefix is left as installed, also once moved.
# usage: test_install.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$(cd "$1" && pwd)
build_dir=$(cd "$2" && pwd)
work=$(mktemp -d /tmp/lwir-install-XXXXXX)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ran_stages() { grep -o '^\[make\] running [^ ]*' | awk '{print $3}' | sort | tr '\n' ' '; }
listing() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }

echo "== cmake --install"
prefix=$work/prefix
cmake --install "$build_dir" --prefix "$prefix" > "$work/log" 2>&1 || { cat "$work/log"; fail "cmake --install failed"; exit 1; }
share=$prefix/share/lensless-lwir
stages=$(make --no-print-directory -C "$source_dir" -f Makefile.pipeline BUILD_DIR="$build_dir" stages | awk '{print $1}')
for stage in $stages report kaist-eval; do
  [ -x "$prefix/bin/lwir-$stage" ] || fail "no $prefix/bin/lwir-$stage"
done
for file in Makefile.pipeline installed.mk pipeline_dag.mk pipelines/status.sh pipelines/dag.sh \
  pipelines/run_stage.sh configs/demo.json configs/paper.json; do
  [ -f "$share/$file" ] || fail "no $share/$file"
done
cmp -s "$share/pipeline_dag.mk" <("$build_dir/bin/lwir-ura" --print-dag) || fail "the installed DAG rules differ from the build's"
# The stages read their code version beside themselves: without it their provenance says "+unknown".
cmp -s "$prefix/bin/code_version.txt" "$build_dir/bin/code_version.txt" ||
  fail "the prefix's bin/code_version.txt is missing or differs from the build's"
installed=$(listing "$prefix")

echo "== a run from the prefix, in another directory"
mkdir -p "$work/user"
in_prefix() { (cd "$work/user" && make --no-print-directory -f "$share/Makefile.pipeline" "$@"); }
in_prefix ura fzp-mask > "$work/log" 2>&1 || { cat "$work/log"; fail "make ura fzp-mask from the prefix failed"; }
[ "$(ran_stages < "$work/log")" = "fzp-mask ura " ] || fail "the prefix ran '$(ran_stages < "$work/log")', expected fzp-mask ura"
! grep -q -E '\[setup\]|Building' "$work/log" || fail "a run from the prefix built or set up: $(grep -E '\[setup\]|Building' "$work/log")"
for file in ura.h5 mask.h5; do [ -f "$work/user/artifacts/demo/$file" ] || fail "no artifacts/demo/$file in the working directory"; done
in_prefix ura fzp-mask > "$work/log" 2>&1
[ -z "$(ran_stages < "$work/log")" ] || fail "a second make from the prefix ran: $(ran_stages < "$work/log")"
in_prefix status > "$work/status" 2>&1 || { cat "$work/status"; fail "status from the prefix failed"; }
grep -q '^ura: up to date$' "$work/status" || { cat "$work/status"; fail "status from the prefix: ura not up to date"; }
grep -q '^kirchhoff-sim: stale: never built' "$work/status" || { cat "$work/status"; fail "status from the prefix: kirchhoff-sim"; }
if in_prefix test > "$work/log" 2>&1; then fail "make test from the prefix succeeded"; fi
grep -q "run it in the source tree" "$work/log" || { cat "$work/log"; fail "make test from the prefix does not say why it is refused"; }

echo "== the prefix moved elsewhere still runs, and is left as installed"
mv "$prefix" "$work/moved"
share=$work/moved/share/lensless-lwir
in_prefix status > "$work/status" 2>&1 || { cat "$work/status"; fail "status from the moved prefix failed"; }
grep -q '^fzp-mask: up to date$' "$work/status" || { cat "$work/status"; fail "status from the moved prefix: fzp-mask"; }
[ "$(listing "$work/moved")" = "$installed" ] || fail "running from the prefix changed files in it"

if [ $failures -gt 0 ]; then echo "$failures failure(s)"; exit 1; fi
echo "install behaves: $(wc -l <<< "$installed") files installed"
