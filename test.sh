#!/usr/bin/env bash
# ./test.sh — install what is missing, build Release into build/ (incrementally), run every test.
# Extra arguments go to ctest (e.g. ./test.sh -R Laplacian).
set -euo pipefail
cd "$(dirname "$0")"
source third_party/bootstrap.sh
lapedit_install_dependencies
lapedit_build
tests/fetch_cgal_meshes.sh build/cgal-data
(cd build && ctest --output-on-failure --timeout 900 -j"$(nproc)" "$@")
# The sanitizer builds and the fuzz regression check (docs/testing.md, docs/robustness.md): opt-in
# with LAPEDIT_SANITIZERS=1 until their CI time is measured on a cold 2-core machine.
if [ $# -eq 0 ] && [ "${LAPEDIT_SANITIZERS:-0}" = 1 ]; then
  tests/sanitize.sh all
  if command -v clang++ >/dev/null; then tests/fuzz/run.sh --regress; fi
fi
