#!/usr/bin/env bash
# Builds huecap's libFuzzer targets (tests/fuzz/, clang with ASan + UBSan) and runs each for a
# while, one after the other, then prints executions per second, total executions, coverage
# and any crash. Exits non-zero when a target broke the readers' contract.
#
#   scripts/fuzz.sh [--readers] [SECONDS] [TARGET ...]
#     --readers  only the file readers (c3d trc csv bvh: core + io, quick to build; CI uses it)
#     SECONDS    per target (default 60)
#     TARGET     e.g. c3d bvh rig_json (default: all)
#
# Seeds: tests/fuzz/seeds/<target>/, the real recordings in $HUECAP_DATA (default
# ../shared/data, read in place, never copied), and skeletons/ for the JSON documents. What
# each run learns is kept in $HUECAP_FUZZ_BUILD/corpus/<target>/ for the next run; a crashing
# input is saved as $HUECAP_FUZZ_BUILD/artifacts/<target>-crash-... with the command to replay it.
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
build="${HUECAP_FUZZ_BUILD:-$top/build-fuzz}"
data="${HUECAP_DATA:-$top/../shared/data}"

readers=(c3d trc csv bvh)
documents=(rig_json marker_colours marker_set skeleton_template)
targets=()
seconds=60
build_target=huecap_fuzzers
for arg in "$@"; do
  case "$arg" in
    --readers) build_target=huecap_fuzz_readers; targets=("${readers[@]}") ;;
    ''|*[!0-9]*) targets+=("$arg") ;;
    *) seconds="$arg" ;;
  esac
done
[ ${#targets[@]} -eq 0 ] && targets=("${readers[@]}" "${documents[@]}")
for t in "${targets[@]}"; do
  case " ${readers[*]} " in *" $t "*) ;; *) build_target=huecap_fuzzers ;; esac
done

clang="${HUECAP_FUZZ_CXX:-$(command -v clang++ || true)}"
if [ -z "$clang" ]; then
  echo "huecap fuzz: clang++ not found (scripts/setup.sh installs it)" >&2
  exit 1
fi
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$clang" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHUECAP_BUILD_FUZZ=ON -DHUECAP_BUILD_TESTS=OFF -DHUECAP_BUILD_RENDER=OFF -DHUECAP_BUILD_BENCH=OFF \
  "${launcher[@]}" >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target "$build_target"

# Inputs up to these sizes: the real files are larger than needed to reach every branch, and
# longer inputs only make each execution slower.
max_len() {
  case "$1" in
    c3d) echo 32768 ;;
    trc|csv|bvh) echo 16384 ;;
    *) echo 8192 ;;
  esac
}
seed_dirs() {
  local dirs=()
  [ -d "$top/tests/fuzz/seeds/$1" ] && dirs+=("$top/tests/fuzz/seeds/$1")
  case "$1" in
    c3d|trc|bvh) [ -d "$data/$1" ] && dirs+=("$data/$1") ;;
    rig_json|marker_colours|marker_set|skeleton_template) dirs+=("$top/skeletons") ;;
  esac
  echo "${dirs[@]}"
}
dict() {
  case "$1" in
    rig_json|marker_colours|marker_set|skeleton_template) echo "$top/tests/fuzz/json.dict" ;;
    *) echo "$top/tests/fuzz/$1.dict" ;;
  esac
}

mkdir -p "$build/corpus" "$build/artifacts" "$build/logs"
summary=()
failed=0
for t in "${targets[@]}"; do
  exe="$build/tests/fuzz/fuzz_$t"
  log="$build/logs/$t.log"
  mkdir -p "$build/corpus/$t"
  echo "huecap fuzz: $t for ${seconds}s (log: $log)"
  # shellcheck disable=SC2046
  set +e
  ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0" UBSAN_OPTIONS="print_stacktrace=1" \
    "$exe" "$build/corpus/$t" $(seed_dirs "$t") -dict="$(dict "$t")" -max_len="$(max_len "$t")" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" >"$log" 2>&1
  status=$?
  set -e
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  features=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  corpus=$(find "$build/corpus/$t" -type f | wc -l)
  line=$(printf '%-18s %9s exec/s %11s runs %6s edges %7s features %6s corpus' \
    "$t" "${rate:-?}" "${runs:-?}" "${cov:-?}" "${features:-?}" "$corpus")
  if [ $status -ne 0 ]; then
    failed=1
    artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -1)
    line+="  FAILED: $(grep -m1 -E 'ERROR: |huecap fuzz: |runtime error|Timeout|out-of-memory' "$log" || echo "exit $status")"
    [ -n "$artifact" ] && line+=$'\n'"    input: $artifact"$'\n'"    replay: $exe $artifact"
  fi
  summary+=("$line")
done

echo
echo "huecap fuzz: ${seconds}s per target"
printf '%s\n' "${summary[@]}"
exit $failed
