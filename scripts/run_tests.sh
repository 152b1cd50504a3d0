#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Quick start 2: install what is missing, build (Release) and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build -j"$(nproc)" --output-on-failure
