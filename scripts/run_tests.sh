#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Quick start 2: install what is missing, build (Release) and run the whole test suite; then
# build again with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan, -O1) and run
# the broken-input corpus and the fast unit tests there. ELBOW_SKIP_SANITIZERS=1 skips that.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build -j"$(nproc)" --output-on-failure
if [[ "${ELBOW_SKIP_SANITIZERS:-0}" == 1 ]]; then exit 0; fi
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DELBOW_SANITIZE=ON > /dev/null
cmake --build build-asan -j"$(nproc)" --target elbow elbow_tests
# The long physics runs (gas solver, bends and scenes, pipe DEM, restart, determinism, the
# coupled probe profiles, the size-distribution runs, the harness) are left to the Release
# pass: under the sanitizers they take minutes each.
slow='test_size_distribution_runs|test_probe_profiles|test_near_wall|test_gas_solver|test_gas_bend|test_gas_scene|test_pipe_dem|test_checkpoint|test_determinism|bench_harness_quick|bench_growth_quick'
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -j"$(nproc)" --output-on-failure -E "$slow"
