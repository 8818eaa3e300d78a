#!/usr/bin/env bash
# ./test.sh — install what is missing, build Release into build/ (incrementally), run every test.
# Extra arguments go to ctest (e.g. ./test.sh -R Laplacian).
set -euo pipefail
cd "$(dirname "$0")"
source third_party/bootstrap.sh
lapedit_install_dependencies
lapedit_build
tests/fetch_cgal_meshes.sh build/cgal-data
tests/fetch_assimp_models.sh build/assimp-data
(cd build && ctest --output-on-failure --timeout 900 -j"$(nproc)" "$@")
# The sanitizer builds (docs/testing.md, docs/robustness.md) run by default after the suite:
# tests/sanitize.sh ci (ThreadSanitizer over the SolveService, test_editor and the replayed test
# sessions; ASan + UBSan + LSan over the whole ctest suite). LAPEDIT_SANITIZERS=0 skips them for
# a quick local run. The fuzz regression check runs when clang is installed.
if [ $# -eq 0 ] && [ "${LAPEDIT_SANITIZERS:-1}" != 0 ]; then
  tests/sanitize.sh ci
  if command -v clang++ >/dev/null; then tests/fuzz/run.sh --regress; fi
fi
