#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the initial particles of bench/dense_box.toml: N spheres of radius 1.5 mm on a
jittered cubic lattice (spacing 2.2 R) inside the 0.1 m box, at rest. Seeded: the same
file every time.

usage: make_dense_box.py OUT.csv [N]
"""
import random
import sys


def main():
    out = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 20000
    radius = 0.0015
    spacing = 2.2 * radius
    side = 0.1
    per_row = int((side - 2 * radius) / spacing)
    rng = random.Random(12345)
    jitter = 0.05 * radius
    with open(out, "w") as f:
        f.write("x,y,z,vx,vy,vz,radius\n")
        k = 0
        layer = 0
        while k < n:
            for j in range(per_row):
                for i in range(per_row):
                    if k == n:
                        break
                    x = radius * 1.1 + spacing * i + rng.uniform(-jitter, jitter)
                    y = radius * 1.1 + spacing * j + rng.uniform(-jitter, jitter)
                    z = radius * 1.1 + spacing * layer + rng.uniform(-jitter, jitter)
                    f.write(f"{x:.9g},{y:.9g},{z:.9g},0,0,0,{radius}\n")
                    k += 1
            layer += 1


if __name__ == "__main__":
    main()
