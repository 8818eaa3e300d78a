#!/usr/bin/env bash
# tests/sanitize.sh asan|tsan|all — the sanitizer builds (docs/robustness.md, docs/testing.md).
#
#   asan  build-asan/: everything with -fsanitize=address,undefined (UBSan fatal), then ctest
#         over the unit tests and the session replays (tests/sanitize.sh asan-full: every test,
#         GL and GUI included).
#   tsan  build-tsan/: the engine, lapedit and test_editor with -fsanitize=thread; runs the
#         Editor's job-thread tests, the SolveService test, and `lapedit replay` over every
#         session in tests/sessions and assets/sessions (the replay worker and its solves).
#
# Each exits non-zero on the first sanitizer report. ./test.sh runs `all` when
# LAPEDIT_SANITIZERS=1. Both trees use ccache like build/.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
mode=${1:-all}
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=true
gen=()
command -v ninja >/dev/null && gen=(-G Ninja)
supp=$root/tests/sanitize
jobs=$(nproc)

configure() {  # dir, extra cmake args...
  local dir=$1
  shift
  [ -f "$dir/CMakeCache.txt" ] && return 0
  cmake -S . -B "$dir" "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DLAPEDIT_BUILD_BENCHMARKS=OFF -DLAPEDIT_BENCH_CGAL=OFF -DLAPEDIT_TSAN_TESTS=OFF "$@" >/dev/null
}

run_asan() {
  local full=$1
  configure build-asan -DLAPEDIT_SANITIZE=address,undefined
  [ -e build-asan/cgal-data ] || ln -s "$root/build/cgal-data" build-asan/cgal-data
  # Mesa and the X libraries keep allocations until exit: those leaks are theirs.
  export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1
  export LSAN_OPTIONS=suppressions=$supp/lsan.supp:print_suppressions=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  if [ "$full" = 1 ]; then
    cmake --build build-asan -j"$jobs"
    (cd build-asan && ctest --output-on-failure --timeout 1800 -j"$jobs")
    return
  fi
  # The subset: every unit test executable (engine, edit, lap, replay, recovery, robustness,
  # ui logic) and the session replays; the render goldens and the GUI tests in asan-full only.
  local units=()
  for src in tests/unit/test_*.cpp; do units+=("$(basename "$src" .cpp)"); done
  cmake --build build-asan -j"$jobs" --target "${units[@]}" test_sessions lap lapedit
  local failed=()
  for t in "${units[@]}"; do
    build-asan/tests/"$t" --gtest_brief=1 >"build-asan/$t.log" 2>&1 || failed+=("$t")
  done
  env -u DISPLAY build-asan/tests/sessions/test_sessions --gtest_brief=1 \
    >build-asan/test_sessions.log 2>&1 || failed+=(test_sessions)
  if [ ${#failed[@]} -gt 0 ]; then
    echo "asan: FAILED: ${failed[*]} (logs in build-asan/<test>.log)" >&2
    return 1
  fi
  echo "asan: ${#units[@]} unit test programs and the session replays passed, no report"
}

run_tsan() {
  configure build-tsan -DLAPEDIT_TSAN=ON -DLAPEDIT_BUILD_GUI=OFF
  cmake --build build-tsan -j"$jobs" --target lapedit test_editor test_solve_service
  # GCC 12's TSan needs ASLR off on kernels with vm.mmap_rnd_bits > 28 (see tests/tsan).
  local launch=()
  if setarch "$(uname -m)" -R true 2>/dev/null; then launch=(setarch "$(uname -m)" -R); fi
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp"
  export OMP_NUM_THREADS=1
  "${launch[@]}" build-tsan/tests/test_editor
  "${launch[@]}" build-tsan/tests/test_solve_service
  local out
  out=$(mktemp -d)
  trap 'rm -rf "$out"' RETURN
  local sessions=("$root"/tests/sessions/*.json "$root"/assets/sessions/*.json)
  "${launch[@]}" build-tsan/bin/lapedit replay "${sessions[@]}" --screenshots none --out "$out" \
    >"$out/log" 2>&1 || { cat "$out/log"; return 1; }
  echo "tsan: replayed ${#sessions[@]} sessions, no race reported"
}

case $mode in
  asan) run_asan 0 ;;
  asan-full) run_asan 1 ;;
  tsan) run_tsan ;;
  all) run_tsan && run_asan 0 ;;
  *) echo "usage: tests/sanitize.sh asan|asan-full|tsan|all" >&2; exit 2 ;;
esac
