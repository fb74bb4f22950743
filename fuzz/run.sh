#!/usr/bin/env bash
# Runs every built fuzzer for a bounded time: fuzz/run.sh BUILD_DIR SECONDS_PER_TARGET
# Seeds: fuzz/corpus/<target>/ (read-only); new inputs go to BUILD_DIR/fuzz/corpus/<target>/,
# crashes to BUILD_DIR/fuzz/artifacts/. Exits 1 if any target found a crash.
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-fuzz}
secs=${2:-60}
list="$build/fuzz/targets.txt"
[ -f "$list" ] || { echo "fuzz: $list missing (configure with -DHRIMPACT_FUZZ=ON)" >&2; exit 2; }
mkdir -p "$build/fuzz/artifacts"
failed=()
while read -r t; do
  [ -n "$t" ] || continue
  bin="$build/fuzz/fuzz_$t"
  work="$build/fuzz/corpus/$t"
  mkdir -p "$work"
  seeds="fuzz/corpus/$t"
  [ -d "$seeds" ] || seeds=""
  echo "fuzz: $t for ${secs}s" >&2
  start=$(date +%s)
  "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -print_final_stats=1 -artifact_prefix="$build/fuzz/artifacts/$t-" \
    "$work" $seeds >"$build/fuzz/$t.log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz/$t.log" | grep -o '[0-9]*$')
  cov=$(grep -o 'cov: [0-9]*' "$build/fuzz/$t.log" | tail -1)
  echo "fuzz: $t: exit $rc, $(( $(date +%s) - start ))s, ${runs:-?} runs, ${cov:-cov: ?}" >&2
  if [ $rc -ne 0 ]; then
    failed+=("$t")
    grep -E 'ERROR|SUMMARY|artifact|==[0-9]+==' "$build/fuzz/$t.log" | head -20 >&2
  fi
done <"$list"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: crashes in: ${failed[*]} (inputs in $build/fuzz/artifacts/; add each as a" \
       "regression case to tests/fuzz/regression_test.cpp)" >&2
  exit 1
fi
echo "fuzz: no crash" >&2
