#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Axial velocity through the H-V bend and just past it, Elbow gas runs against the OpenFOAM
lines of fine/bend_lines (sample_bend.py): every 4th point from the inner to the outer wall.

usage: /usr/bin/python3 compare_bend.py ELBOW_DIR [ELBOW_DIR ...]
"""
import csv
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "scripts"))
import plot_bend_profiles as pb  # noqa: E402

LINES = (("bend_0", 0), ("bend_30", 30), ("bend_60", 60), ("bend_90", 90), ("post_0p25", 90), ("post_0p5", 90))


def reference_line(name):
    with open(os.path.join(HERE, "fine", "bend_lines", f"{name}_U.csv")) as f:
        return np.array([[float(r[k]) for k in ("x", "y", "z", "U_0", "U_1", "U_2")] for r in csv.DictReader(f)])


def main():
    runs = [pb.load(d) for d in sys.argv[1:]]
    for name, angle in LINES:
        t = math.radians(angle)
        tangent = np.array([math.cos(t), 0.0, math.sin(t)])
        ref = reference_line(name)
        print(f"{name}: s/D  reference  " + "  ".join(sys.argv[1:]))
        for r in ref[::4]:
            s = np.linalg.norm(r[:3] - ref[0, :3]) / pb.D
            elbow = [pb.sample(o, h, i, v, r[:3]) @ tangent for o, h, i, v, _ in runs]
            print(f"  {s:.2f} {r[3:] @ tangent:8.2f}  " + "  ".join(f"{x:8.2f}" for x in elbow))


if __name__ == "__main__":
    main()
