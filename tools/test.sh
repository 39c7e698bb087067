#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs every test (C++, Python, Blender),
# then builds the C++ tests again under AddressSanitizer and UndefinedBehaviorSanitizer and runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

./tools/setup.sh

# Blender 4.3 (Debian trixie in /var/cache/meshmorph/trixie, made or refreshed by tools/trixie.sh):
# the build below then also makes the Python 3.13 module and ctest runs the Blender tests in 4.3 too.
./tools/trixie.sh
export MESHMORPH_BLENDER43=ON

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
(cd build && ctest --output-on-failure --no-tests=error -j"$jobs")

# The benchmark must keep building and running; its figures come from the full run (native/bench).
./build/native/bench/meshmorph_bench_simplify --quick
./build/native/bench/meshmorph_bench_param --quick
./build/native/bench/meshmorph_bench_morph --quick
./build/native/bench/meshmorph_bench_interpolate --quick
./build/native/bench/meshmorph_bench_ground_truth --quick
./tools/fuzz.sh 30  # every reader, the pairs JSON and validate_mesh under libFuzzer, 30 s each

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMESHMORPH_SANITIZE=ON \
  -DMESHMORPH_PYTHON=OFF -DMESHMORPH_BENCH=OFF
cmake --build build-asan -j"$jobs"
# Under the sanitizers everything but the long tests (cancelling at 20 moments, whose latencies a 10x
# slower build cannot meet) and the primitive bed (216 morphs, 4 minutes in Release): both run above.
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure --no-tests=error -j"$jobs" -LE long -E PrimitiveBed)
echo "test.sh: all tests passed"
