#!/usr/bin/env bash
# ./test.sh — install what is missing, build Release into build/ (incrementally), run every test.
# Extra arguments go to ctest (e.g. ./test.sh -R Laplacian).
set -euo pipefail
cd "$(dirname "$0")"
source third_party/bootstrap.sh
lapedit_install_dependencies
lapedit_build
tests/fetch_cgal_meshes.sh build/cgal-data
cd build
ctest --output-on-failure --timeout 900 -j"$(nproc)" "$@"
