#!/usr/bin/env bash
# ./test.sh — install what is missing, build Release into build/ (incrementally), run every test.
# Extra arguments go to ctest (e.g. ./test.sh -R Laplacian). At the end (also when a step fails)
# it prints each step's wall time; docs/testing.md describes the steps.
set -euo pipefail
cd "$(dirname "$0")"
source third_party/bootstrap.sh

step_names=()
step_seconds=()
step_status=()
current_step=""
current_start=0
step() {  # name, command...: runs one step and records its wall time
  current_step=$1 current_start=$SECONDS
  shift
  "$@"
  step_names+=("$current_step")
  step_seconds+=($((SECONDS - current_start)))
  step_status+=(ok)
  current_step=""
}
print_times() {
  local rc=$? i total=0
  if [ -n "$current_step" ]; then
    step_names+=("$current_step")
    step_seconds+=($((SECONDS - current_start)))
    step_status+=("FAILED (exit $rc)")
  fi
  [ ${#step_names[@]} -eq 0 ] && return
  echo
  echo "test.sh: wall time per step"
  for i in "${!step_names[@]}"; do
    printf '  %-22s %6d s  %s\n' "${step_names[$i]}" "${step_seconds[$i]}" "${step_status[$i]}"
    total=$((total + step_seconds[i]))
  done
  printf '  %-22s %6d s\n' total "$total"
}
trap print_times EXIT

step install lapedit_install_dependencies
step configure lapedit_configure
step build lapedit_build
step fetch tests/fetch_cgal_meshes.sh build/cgal-data
step fetch-assimp tests/fetch_assimp_models.sh build/assimp-data
step "Release ctest" bash -c 'cd build && exec ctest --output-on-failure --timeout 900 -j"$(nproc)" "$@"' ctest "$@"
# The sanitizer builds (docs/testing.md, docs/robustness.md) run by default after the suite:
# tests/sanitize.sh ci (ThreadSanitizer over the SolveService, test_editor and the replayed test
# sessions; ASan + UBSan + LSan over the whole ctest suite). LAPEDIT_SANITIZERS=0 skips them for
# a quick local run. Fuzzing itself (tests/fuzz/run.sh SECONDS, a clang tree) is not part of it.
if [ $# -eq 0 ] && [ "${LAPEDIT_SANITIZERS:-1}" != 0 ]; then
  step "TSan build+run" tests/sanitize.sh tsan
  step "TSan test_editor" tests/sanitize.sh tsan-editor
  step "ASan build+run" tests/sanitize.sh asan
  # The fuzz targets' regression inputs, replayed by the ASan tree's builds of the targets.
  step "fuzz regress" env FUZZ_BUILD_DIR="$PWD/build-asan" tests/fuzz/run.sh --regress
fi
