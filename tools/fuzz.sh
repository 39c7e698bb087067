#!/usr/bin/env bash
# Fuzzes every reader, the pairs JSON and validate_mesh for SECONDS each (default 30): builds the
# libFuzzer targets of native/fuzz in build-fuzz (clang++, ASan + UBSan) and runs each from its
# committed seed corpus. Fails on any finding: a crash, a sanitizer report, an input slower than
# the timeout, memory beyond the limits, or a refusal that is not one error line (fuzz_support.h).
# Findings are saved as build-fuzz/findings/TARGET-crash-... ; make each a file under
# tests/data/regressions/ with a test of its one-line outcome.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
jobs=${JOBS:-$(nproc)}

cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DMESHMORPH_FUZZ=ON \
  -DMESHMORPH_PYTHON=OFF -DMESHMORPH_TESTS=OFF -DMESHMORPH_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"$jobs"

targets=(fuzz_off fuzz_obj fuzz_ply_ascii fuzz_ply_binary fuzz_stl_ascii fuzz_stl_binary fuzz_pairs fuzz_validate_mesh)
mkdir -p build-fuzz/findings build-fuzz/logs
failed=()
for target in "${targets[@]}"; do
  # New inputs go to a scratch corpus; the committed seeds stay as they are.
  work=build-fuzz/corpus/$target
  mkdir -p "$work"
  log=build-fuzz/logs/$target.log
  # -timeout: inputs are at most 64 KiB, so a linear reader takes milliseconds; 5 s is a hang.
  # -rss_limit_mb / -malloc_limit_mb: the gross ceiling; fuzz_support.h checks the per-byte bound.
  if ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
     "build-fuzz/native/fuzz/$target" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
       -malloc_limit_mb=512 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix="build-fuzz/findings/$target-" "$work" "native/fuzz/corpus/$target" >"$log" 2>&1; then
    stats=$(grep -E '^#[0-9]+.*(DONE|pulse)' "$log" | tail -1 || true)
    echo "fuzz.sh: $target: no findings; $stats"
  else
    echo "fuzz.sh: $target: FINDING (see $log and build-fuzz/findings/)"
    tail -n 30 "$log"
    failed+=("$target")
  fi
done
if ((${#failed[@]})); then
  echo "fuzz.sh: findings in ${failed[*]}"
  exit 1
fi
echo "fuzz.sh: no findings in ${#targets[@]} targets (${seconds} s each)"
