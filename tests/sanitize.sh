#!/usr/bin/env bash
# tests/sanitize.sh MODE — the sanitizer builds (docs/robustness.md, docs/testing.md). Each tree
# is RelWithDebInfo at -O1 -g1, without the benchmarks and CGAL's bench reference, with ccache,
# and compiles the engine and ui libraries as unity sources (LAPEDIT_UNITY_BUILD); the ASan tree
# also groups the test programs by area, from unity sources (LAPEDIT_UNITY_TESTS).
#
#   ci          what ./test.sh runs by default (LAPEDIT_SANITIZERS=0 skips it): tsan,
#               tsan-editor and asan.
#   tsan        build-tsan/ (-DLAPEDIT_TSAN=ON, no GUI): test_solve_service, and `lapedit replay`
#               over tests/sessions and assets/sessions/demo.json (an Editor: the SolveService
#               worker and the job thread).
#   tsan-editor test_editor under TSan (the Editor's job threads driven directly).
#   asan        build-asan/ (-fsanitize=address,undefined, UBSan fatal and in the product
#               sources only, LSan on with tests/sanitize/lsan.supp): the whole ctest suite, GL
#               and GUI included.
#   asan-quick  the same tree: the unit test programs and the session replays only.
#   all         the same as ci.
#
# Each exits non-zero on the first sanitizer report.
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
    -DLAPEDIT_BUILD_BENCHMARKS=OFF -DLAPEDIT_BENCH_CGAL=OFF -DLAPEDIT_TSAN_TESTS=OFF \
    -DLAPEDIT_UNITY_BUILD=ON "$@" >/dev/null
}

# The environment of every sanitized process (the tests' children, bin/lapedit and bin/lap, inherit
# it). LeakSanitizer: tests/sanitize/lsan.supp names only Mesa, LLVM and X library frames.
asan_environment() {
  # allocator_may_return_null: an allocation too large to serve fails as it does without ASan
  # (std::bad_alloc, which lapedit names), instead of aborting the process.
  export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=0:allocator_may_return_null=1
  export LSAN_OPTIONS=suppressions=$supp/lsan.supp:print_suppressions=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # llvmpipe renders in the calling thread (its images are the same at any thread count): once
  # LeakSanitizer's stop-the-world tracer crashed at exit among llvmpipe's rasterizer threads.
  export LP_NUM_THREADS=0
}

# The environment of every TSan process. Thread pools of uninstrumented libraries (OpenMP,
# OpenBLAS) synchronise where TSan cannot see it: one thread each, so every thread TSan watches
# is lapedit's. OMP_NUM_THREADS is not enough: CHOLMOD's supernodal factorization asks for 4
# OpenMP threads explicitly (a num_threads clause), which only OMP_THREAD_LIMIT caps. Without
# it test_editor never ended: every copy CHOLMOD's OpenMP threads made into a factor was a
# race report (their barrier is invisible to TSan) against SweepFactor::build's read of it.
tsan_environment() {
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp"
  export OMP_NUM_THREADS=1 OMP_THREAD_LIMIT=1 OPENBLAS_NUM_THREADS=1
}

# ctest in build-asan with ARGS. LeakSanitizer's tracer has crashed at a test program's exit after
# all its tests passed ("Tracer caught signal 11", "LeakSanitizer has encountered a fatal
# error"): that failure is the sanitizer's own, not a report. Only when the log shows that and no
# report or failed test, the failed tests run once more; every other failure stands.
asan_ctest() {
  (cd build-asan && ctest "$@") && return 0
  local log=build-asan/Testing/Temporary/LastTest.log
  if grep -q "LeakSanitizer has encountered a fatal error" "$log" &&
    ! grep -q -e "ERROR: AddressSanitizer" -e "ERROR: LeakSanitizer: detected" \
      -e "runtime error:" -e "\[  FAILED  \]" "$log"; then
    echo "asan: LeakSanitizer's tracer crashed at exit (no report); the failed tests once more" >&2
    (cd build-asan && ctest --rerun-failed --output-on-failure --timeout 1800)
    return
  fi
  return 1
}

run_asan() {
  local quick=$1
  # The test programs grouped by area and compiled as unity sources (LAPEDIT_UNITY_TESTS), with
  # ASan but without UBSan in their own sources (LAPEDIT_TEST_UBSAN=OFF): UBSan checks the engine,
  # ui and app sources, the code under test; docs/testing.md has the price and what it buys.
  configure build-asan -DLAPEDIT_SANITIZE=address,undefined -DLAPEDIT_UNITY_TESTS=ON \
    -DLAPEDIT_TEST_UBSAN=OFF
  [ -e build-asan/cgal-data ] || ln -s "$root/build/cgal-data" build-asan/cgal-data
  [ -e build-asan/assimp-data ] || ln -s "$root/build/assimp-data" build-asan/assimp-data
  asan_environment
  if [ "$quick" = 0 ]; then
    # Every test of the suite: unit, render (headless EGL on llvmpipe), sessions, the GUI under
    # Xvfb; the label asan_skip marks tests that only repeat work without new code paths.
    cmake --build build-asan -j"$jobs"
    asan_ctest --output-on-failure --timeout 1800 -j"$jobs" -LE "asan_skip|xvfb"
    # The tests under Xvfb open a GLX context through GLFW: at exit glvnd unloads Mesa's GLX
    # driver before LeakSanitizer runs, so the driver's own allocations (its strdup'ed option
    # names) show `<unknown module>` frames that no suppression can name. They run with ASan and
    # UBSan but without the leak check; the same frame, panel and session code is leak-checked
    # above through EGL by tests/app's headless editor.
    (cd build-asan && ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=0 \
      ctest --output-on-failure --timeout 1800 -L xvfb -LE asan_skip)
    echo "asan: the whole ctest suite passed with ASan + UBSan (+ LSan but under Xvfb), no report"
    return
  fi
  # asan-quick: every unit test program (one per area, or one per file in a tree configured
  # without LAPEDIT_UNITY_TESTS; CMake lists them) and the session replays.
  cmake --build build-asan -j"$jobs" --target lapedit_unit_tests test_sessions lap lapedit
  local units=()
  mapfile -t units <build-asan/tests/unit_test_programs.txt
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
  cmake --build build-tsan -j"$jobs" --target lapedit test_solve_service
  # GCC 12's TSan needs ASLR off on kernels with vm.mmap_rnd_bits > 28 (see tests/tsan).
  local launch=()
  if setarch "$(uname -m)" -R true 2>/dev/null; then launch=(setarch "$(uname -m)" -R); fi
  tsan_environment
  "${launch[@]}" build-tsan/tests/test_solve_service --gtest_brief=1
  local out
  out=$(mktemp -d)
  trap "rm -rf '$out'" RETURN
  # The replay runs an Editor: its SolveService worker and its job thread (membranes,
  # parameterizations, fields). armadillo_arm.json is left out: 26K vertices take ~9 minutes
  # under TSan for no code path the others miss.
  local sessions=("$root"/tests/sessions/*.json "$root"/assets/sessions/demo.json)
  "${launch[@]}" build-tsan/bin/lapedit replay "${sessions[@]}" --screenshots none --out "$out/r" \
    >"$out/log" 2>&1 || { cat "$out/log"; return 1; }
  echo "tsan: test_solve_service and the replay of ${#sessions[@]} sessions, no race reported"
}

# test_editor under TSan: the Editor's job threads and its SolveService driven directly (40 s
# here once CHOLMOD's OpenMP threads were capped, see tsan_environment).
run_tsan_editor() {
  configure build-tsan -DLAPEDIT_TSAN=ON -DLAPEDIT_BUILD_GUI=OFF
  cmake --build build-tsan -j"$jobs" --target test_editor
  local launch=()
  if setarch "$(uname -m)" -R true 2>/dev/null; then launch=(setarch "$(uname -m)" -R); fi
  tsan_environment
  "${launch[@]}" build-tsan/tests/test_editor --gtest_brief=1
}

timed() {  # name, command...: runs it and prints how long it took
  local name=$1 t0=$SECONDS
  shift
  "$@"
  echo "sanitize: $name took $((SECONDS - t0)) s"
}

case $mode in
  asan) timed asan run_asan 0 ;;
  asan-quick) timed asan-quick run_asan 1 ;;
  tsan) timed tsan run_tsan ;;
  all | ci) timed tsan run_tsan && timed tsan-editor run_tsan_editor && timed asan run_asan 0 ;;
  tsan-editor) timed tsan-editor run_tsan_editor ;;
  *) echo "usage: tests/sanitize.sh asan|asan-quick|tsan|tsan-editor|all|ci" >&2; exit 2 ;;
esac
