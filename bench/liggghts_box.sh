#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The dense box side by side with LIGGGHTS (Debian's liggghts package): the same 20,000
# particles (bench/make_dense_box.py, as bench/dense_box.toml), the same contact law
# (Hertz-Mindlin with tangential history, Coulomb friction, constant-torque rolling
# friction), the same material (G = 1e7 Pa, nu = 0.3, e = 0.4, mu = 0.3, mu_r = 0.005,
# 1123 kg/m^3), walls, gravity and step (5e-6 s), one thread each, in alternating rounds.
# Prints each run's loop time, ns per particle-step and the ratio LIGGGHTS / Elbow.
#   bench/liggghts_box.sh [ELBOW_BINARY] [STEPS] [ROUNDS]
# Installs liggghts with apt-get when it is missing (as root).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
elbow=${1:-$here/../build/elbow}
steps=${2:-20000}
rounds=${3:-2}
n=20000
if ! command -v liggghts > /dev/null; then
  echo "liggghts not found: installing Debian's package" >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q liggghts > /dev/null
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[[ -n ${KEEP:-} ]] && trap - EXIT && echo "work folder: $work" >&2
/usr/bin/python3 "$here/make_dense_box.py" "$work/dense_box.csv" "$n"
cp "$here/dense_box.toml" "$work/dense_box.toml"

# The particles as a LIGGGHTS data file (atom_style granular: id type diameter density x y z).
/usr/bin/python3 - "$work" <<'EOF'
import csv, sys
work = sys.argv[1]
rows = list(csv.DictReader(open(f"{work}/dense_box.csv")))
with open(f"{work}/box.data", "w") as f:
    f.write(f"dense box\n\n{len(rows)} atoms\n1 atom types\n\n")
    f.write("0 0.1 xlo xhi\n0 0.1 ylo yhi\n0 0.2 zlo zhi\n\nAtoms\n\n")
    for i, r in enumerate(rows, 1):
        f.write(f"{i} 1 {2 * float(r['radius']):.17g} 1123 {r['x']} {r['y']} {r['z']}\n")
EOF

# Young's modulus from G and nu: E = 2 G (1 + nu). Skin 0.5 R, rebuilt when a particle has
# moved half the skin (LIGGGHTS' default check).
cat > "$work/box.in" <<EOF
units si
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
processors 1 1 1
read_data $work/box.data
neighbor 0.00075 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 2.6e7
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.4
fix m4 all property/global coefficientFriction peratomtypepair 1 0.3
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.005
pair_style gran model hertz tangential history rolling_friction cdt
pair_coeff * *
timestep 5e-6
fix gravity all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 zplane 0.0
fix lid all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 zplane 0.2
fix x0 all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 xplane 0.0
fix x1 all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 xplane 0.1
fix y0 all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 yplane 0.0
fix y1 all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 yplane 0.1
fix integrate all nve/sphere
thermo 5000
run $steps
EOF

duration=$(/usr/bin/python3 -c "print($steps * 5e-6)")
declare -a lig elb
for ((r = 1; r <= rounds; ++r)); do
  (cd "$work" && liggghts -echo none -log none -in box.in > "lig$r.log" 2>&1) ||
    { tail -20 "$work/lig$r.log"; exit 1; }
  t=$(sed -n 's/^Loop time of \([0-9.e+-]*\) on .*/\1/p' "$work/lig$r.log" | tail -1)
  lig+=("$t")
  "$elbow" run "$work/dense_box.toml" --out "$work/elbow$r" --force --quiet --threads 1 \
    --set scene.duration="$duration" --set output.snapshot_interval="$duration" > "$work/elbow$r.log" 2>&1 ||
    { tail -20 "$work/elbow$r.log"; exit 1; }
  # the systems' time per step (the stepping loop, as LIGGGHTS' loop time): the profile's sum
  e=$(/usr/bin/python3 -c "
import json; s = json.load(open('$work/elbow$r/summary.json'))
print(sum(e['seconds'] for e in s['profile']))")
  w=$(sed -n 's/.* in \([0-9.]*\) s wall on .*/\1/p' "$work/elbow$r.log" | head -1)
  elb+=("$e")
  echo "round $r: LIGGGHTS loop $t s; Elbow systems $e s (wall $w s)"
done
/usr/bin/python3 - "$n" "$steps" "${lig[*]}" "${elb[*]}" <<'EOF'
import sys
n, steps = int(sys.argv[1]), int(sys.argv[2])
lig = [float(x) for x in sys.argv[3].split()]
elb = [float(x) for x in sys.argv[4].split()]
ns = lambda t: t / (n * steps) * 1e9
print(f"LIGGGHTS: best {ns(min(lig)):.0f} ns per particle-step ({', '.join(f'{ns(t):.0f}' for t in lig)})")
print(f"Elbow:    best {ns(min(elb)):.0f} ns per particle-step ({', '.join(f'{ns(t):.0f}' for t in elb)})")
print(f"LIGGGHTS / Elbow, best against best: {min(lig) / min(elb):.2f}x (one thread each, {n} particles, {steps} steps)")
EOF
