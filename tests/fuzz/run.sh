#!/usr/bin/env bash
# tests/fuzz/run.sh SECONDS [target ...]  — builds the libFuzzer targets with clang in
# build-fuzz/ (the engine with coverage, ASan and UBSan) and fuzzes each target for SECONDS
# (default: all six; FUZZ_JOBS=N runs N targets at once, default 1; FUZZ_MAX_LEN=N caps the
# input size, default 65536). Corpora grow in
# build-fuzz/corpus/<target>/ (seeded from tests/fuzz/seeds, assets/, tests/sessions and the small
# libcgal-demo meshes); crashes go to build-fuzz/artifacts/<target>/, logs to build-fuzz/logs/.
# Prints one line per target: executions, executions per second, findings.
#
# tests/fuzz/run.sh --regress  — builds the targets and runs each once over its seeds and
# tests/fuzz/regressions/<target>/ (every crash ever found). Exit status 1 if any input crashes.
# With FUZZ_BUILD_DIR=build-asan it uses the gcc ASan + UBSan tree of tests/sanitize.sh, where
# the same targets are built with tests/fuzz/regress_main.cpp instead of libFuzzer: the check
# ./test.sh runs, without a clang tree of its own.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
all=(fuzz_off fuzz_obj fuzz_ply fuzz_stl fuzz_session fuzz_lap_options)

mode=fuzz
seconds=${1:?usage: tests/fuzz/run.sh SECONDS [target ...] | --regress}
shift
[ "$seconds" = "--regress" ] && mode=regress
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

# A tree configured without LAPEDIT_FUZZ (the ASan tree) has regression drivers, no fuzzer.
if [ -f "$build/CMakeCache.txt" ] && ! grep -q '^LAPEDIT_FUZZ:BOOL=ON' "$build/CMakeCache.txt"; then
  if [ "$mode" != regress ]; then
    echo "tests/fuzz/run.sh: $build is not a libFuzzer tree: only --regress runs there" >&2
    exit 2
  fi
elif ! command -v clang++ >/dev/null; then
  echo "tests/fuzz/run.sh: clang++ not found (apt-get install clang)" >&2
  exit 2
fi

export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=true
if [ ! -f "$build/CMakeCache.txt" ]; then
  gen=()
  command -v ninja >/dev/null && gen=(-G Ninja)
  # -O1 -g1: libFuzzer's usual level, and line tables for the reports (docs/testing.md: the
  # compile time against RelWithDebInfo's -O2 -g).
  CC=clang CXX=clang++ cmake -S . -B "$build" "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DLAPEDIT_FUZZ=ON -DLAPEDIT_BUILD_GUI=OFF -DLAPEDIT_BUILD_TESTS=OFF \
    -DLAPEDIT_BUILD_BENCHMARKS=OFF >/dev/null
fi
# FUZZ_NO_BUILD=1: use the targets as built (another build of the tree may be running).
[ "${FUZZ_NO_BUILD:-0}" = 1 ] || cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"

# The seeds of each target: small real files of its format.
seed_dirs() {
  local meshes=$root/build/cgal-data/data/meshes
  case $1 in
    fuzz_off) echo "$root/assets/meshes"; [ -d "$meshes" ] && echo "$meshes" ;;
    fuzz_obj) echo "$root/tests/fuzz/seeds/obj" ;;
    fuzz_ply) echo "$root/tests/fuzz/seeds/ply" ;;
    fuzz_stl) echo "$root/tests/fuzz/seeds/stl" ;;
    fuzz_session) echo "$root/assets/sessions"; echo "$root/tests/sessions" ;;
    fuzz_lap_options) echo "$root/tests/fuzz/seeds/lap_options" ;;
  esac
}
make_corpus() {
  local t=$1 dir=$build/corpus/$1
  mkdir -p "$dir"
  while read -r d; do
    # Files up to 64 KB: larger ones only slow every mutation down.
    find "$d" -maxdepth 1 -type f -size -64k \
      \( -name '*.off' -o -name '*.obj' -o -name '*.ply' -o -name '*.stl' -o -name '*.json' \
         -o -name 'args*' \) -exec cp -n {} "$dir/" \;
  done < <(seed_dirs "$t")
  echo "$dir"
}

if [ "$mode" = regress ]; then
  status=0
  for t in "${targets[@]}"; do
    inputs=("$(make_corpus "$t")")
    [ -d "$root/tests/fuzz/regressions/$t" ] && inputs+=("$root/tests/fuzz/regressions/$t")
    if "$build/fuzz/$t" -runs=0 "${inputs[@]}" >"$build/$t.regress.log" 2>&1; then
      echo "fuzz regress: $t: $(grep -c . <(ls "${inputs[@]}")) inputs, no crash"
    else
      echo "fuzz regress: $t: FAILED, see $build/$t.regress.log" >&2
      status=1
    fi
  done
  exit $status
fi

mkdir -p "$build/logs"
run_one() {
  local t=$1 corpus artifacts=$build/artifacts/$1/
  corpus=$(make_corpus "$t")
  mkdir -p "$artifacts"
  # -rss_limit_mb: a reader that allocates what a lying header says is a finding too.
  "$build/fuzz/$t" "$corpus" -max_total_time="$seconds" -print_final_stats=1 \
    -rss_limit_mb=2048 -timeout=10 -max_len="${FUZZ_MAX_LEN:-65536}" -artifact_prefix="$artifacts" \
    >"$build/logs/$t.log" 2>&1 || true
  local runs per_s findings
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/logs/$t.log" | tail -1)
  per_s=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$build/logs/$t.log" | tail -1)
  findings=$(find "$artifacts" -type f | wc -l)
  echo "$t: ${runs:-?} executions, ${per_s:-?}/s, corpus $(ls "$corpus" | wc -l) files," \
    "$findings findings (${artifacts})"
}
jobs_max=${FUZZ_JOBS:-1}
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do sleep 1; done
  run_one "$t" &
done
wait
