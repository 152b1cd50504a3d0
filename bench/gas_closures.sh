#!/usr/bin/env bash
# The gas-only bends with both turbulence closures (docs/gas.md, "Turbulence"), side by side
# from one binary: each scene's pressure drop, and for H-V the axial profiles and the
# secondary flow past the bend against the OpenFOAM k-epsilon reference
# (bench/reference/openfoam_hv_bend/fine), plus the H-V grid (5 -> 4 mm) and time-step
# (halved) checks of each closure.
#   bench/gas_closures.sh [BIN] [OUT_DIR]
set -euo pipefail
bin=${1:-build/elbow}
out=${2:-$(mktemp -d)}
ref=bench/reference/openfoam_hv_bend/fine
mkdir -p "$out"
run() { # name scene closure [extra --set ...]
  local name=$1 scene=$2 closure=$3
  shift 3
  local log
  log=$("$bin" run "$scene" --out "$out/$name" --force --threads 2 --quiet \
    --set "gas.turbulence=\"$closure\"" "$@" 2>&1)
  printf '%-28s %-14s %s  (%s s wall)\n' "$name" "$closure" \
    "$(sed -n 's/^gas: pressure drop \([0-9.]*\) Pa.*/dp \1 Pa/p' <<<"$log")" \
    "$(sed -n 's/.* in \([0-9.]*\) s wall on .*/\1/p' <<<"$log")"
}
echo "# $("$bin" --version), $(date -u +%F)"
for closure in mixing_length k_epsilon; do
  for s in hv vh hh; do
    run "${s}_${closure}" "scenes/${s}_bend_gas.toml" "$closure"
  done
  run "hv_${closure}_4mm" scenes/hv_bend_gas.toml "$closure" --set gas.cell_size=0.004
  run "hv_${closure}_dt2.5e-4" scenes/hv_bend_gas.toml "$closure" --set gas.dt=2.5e-4
done
for closure in mixing_length k_epsilon; do
  for v in "" _4mm _dt2.5e-4; do
    echo "## H-V, $closure$v: past the bend against $ref"
    /usr/bin/python3 scripts/plot_bend_profiles.py "$out/hv_${closure}$v" "$out/hv_${closure}$v.png" \
      --reference "$ref/profiles.csv" --trim 0.05 --secondary "$ref/secondary.csv" | grep -v '^wrote'
  done
done
