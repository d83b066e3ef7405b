#!/usr/bin/env bash
# Builds the `fuzz` preset and runs each libFuzzer target for a fixed time (fuzz/README.md).
#   fuzz/run.sh [seconds per target, default 60] [target...]
# Environment: WBMO_FUZZ_BUILD_DIR (default build/fuzz), WBMO_FUZZ_JOBS (build jobs and targets
# fuzzed at once, default nproc).
# Exit 1 when a target crashed; its input is copied to tests/data/fuzz_regressions/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(bvh mvnx lift_box_config robot_yaml promp_json weights_json unit_file)
fi
build="${WBMO_FUZZ_BUILD_DIR:-build/fuzz}"
jobs="${WBMO_FUZZ_JOBS:-$(nproc)}"
cmake --preset fuzz -B "$build" > /dev/null
fuzzers=()
for t in "${targets[@]}"; do fuzzers+=("fuzz_$t"); done
cmake --build "$build" -j"$jobs" --target "${fuzzers[@]}"

scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

# One target on a scratch copy of its seed corpus; its exit status in $scratch/<t>/rc.
fuzz_one() {
  local t="$1"
  mkdir -p "$scratch/$t/corpus" "$scratch/$t/artifacts"
  cp -r "fuzz/corpus/$t/." "$scratch/$t/corpus/"
  local rc=0
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$scratch/$t/artifacts/" \
    "$scratch/$t/corpus" > "$scratch/$t/log" 2>&1 || rc=$?
  echo "$rc" > "$scratch/$t/rc"
}

echo "fuzz: ${#targets[@]} targets, $seconds s each, $jobs at a time"
running=0
for t in "${targets[@]}"; do
  fuzz_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true

failed=()
for t in "${targets[@]}"; do
  rc="$(cat "$scratch/$t/rc" 2>/dev/null || echo 1)"
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$scratch/$t/log" \
    | sed "s/^/fuzz: $t: /" || true
  if [ "$rc" -ne 0 ] || [ -n "$(ls -A "$scratch/$t/artifacts")" ]; then
    failed+=("$t")
    mkdir -p "tests/data/fuzz_regressions/$t"
    cp "$scratch/$t/artifacts/"* "tests/data/fuzz_regressions/$t/" 2>/dev/null || true
    tail -60 "$scratch/$t/log"
    echo "fuzz: $t FAILED (exit $rc); input(s) copied to tests/data/fuzz_regressions/$t/"
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in ${failed[*]}"
  exit 1
fi
echo "fuzz: ${#targets[@]} targets, $seconds s each, no finding"
