#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Quick start 1: install what is missing, build (Release), install elbow (default prefix
# /usr/local, ELBOW_PREFIX to change it) and run the default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
# elbow on PATH: PREFIX/bin/elbow with its scenes and plot scripts in PREFIX/share/elbow
# (the binary finds them relative to itself, so the clone may move or go).
prefix="${ELBOW_PREFIX:-/usr/local}"
cmake --install build --prefix "$prefix" > /dev/null
scene="${1:-scenes/hv_bend.toml}" # the coupled H-V case (simplified model), 3 s
"$prefix/bin/elbow" run "$scene" --force --out "out/$(basename "$scene" .toml)"
