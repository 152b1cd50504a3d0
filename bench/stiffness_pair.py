# SPDX-License-Identifier: MIT
"""The paper's stiffness pair on the dry H-V bend, as the harness forms its DEM speedup, for
one or more elbow binaries side by side in alternating rounds: G = 1e9 Pa at 6.65e-7 s against
G = 1e7 Pa at 5e-6 s (the paper's time steps), scenes/hv_bend_dry.toml shortened to the
harness's 0.05 s, 2 threads. DEM seconds: the sum of the per-step systems (bench/harness_report.py's
groups), best of the rounds; the ideal is the time-step ratio 7.52.

  /usr/bin/python3 bench/stiffness_pair.py LABEL=BINARY[=SCENE] ... [--rounds 3]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness_report import DEM_GROUPS, group_of  # noqa: E402

PAIR = ((1e9, 6.65e-7), (1e7, 5e-6))
IDEAL = PAIR[1][1] / PAIR[0][1]


def run(binary, scene, shear_modulus, dt, duration):
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([binary, "run", scene, "--out", out, "--force", "--quiet", "--threads", "2",
                        "--set", f"scene.duration={duration}",
                        "--set", f"material.particle.shear_modulus={shear_modulus}",
                        "--set", f"material.wall.shear_modulus={shear_modulus}",
                        "--set", f"dem.dt={dt}", "--set", "dem.allow_unstable=true"],
                       check=True, capture_output=True)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    dem = sum(e["seconds"] for e in summary["profile"] if group_of(e["system"]) in DEM_GROUPS)
    return dem, summary["wall_time"]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sides", nargs="+", help="LABEL=BINARY[=SCENE]")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--duration", type=float, default=0.05)
    a = ap.parse_args()
    sides = []
    for s in a.sides:
        parts = s.split("=")
        scene = parts[2] if len(parts) > 2 else os.path.join(here, "..", "scenes", "hv_bend_dry.toml")
        sides.append((parts[0], parts[1], scene))
    best = {}
    for _ in range(a.rounds):
        for label, binary, scene in sides:
            for g, dt in PAIR:
                dem, wall = run(binary, scene, g, dt, a.duration)
                if (label, g) not in best or dem < best[(label, g)][0]:
                    best[(label, g)] = (dem, wall)
    for label, _, _ in sides:
        (s_dem, s_wall), (f_dem, f_wall) = best[(label, PAIR[0][0])], best[(label, PAIR[1][0])]
        print(f"{label}: DEM seconds G=1e9 {s_dem:.4f}, G=1e7 {f_dem:.4f}: DEM speedup "
              f"{s_dem / f_dem:.3f} = {100 * s_dem / f_dem / IDEAL:.1f} % of {IDEAL:.2f}; "
              f"wall {s_wall:.3f} / {f_wall:.3f} = {s_wall / f_wall:.2f}")


if __name__ == "__main__":
    main()
