#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Quick start 1: install what is missing, build (Release) and run the default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
scene="${1:-scenes/hv_bend.toml}" # the coupled H-V case (simplified model), 3 s
./build/elbow run "$scene" --force --out "out/$(basename "$scene" .toml)"
