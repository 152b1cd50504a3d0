#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the initial particles of bench/dense_box.toml: N spheres of radius 1.5 mm on a
jittered cubic lattice inside a box of the given side (default 0.1 m), at rest, filled
layer by layer from the floor. Seeded: the same file every time.

Defaults (lattice spacing 2.2 R, jitter 0.05 R) are the 20,000-particle box of bench_dem.
bench_dem --box starts from a compressed lattice instead (spacing just under 2 R, jitter
smaller than the compression, rows spanning the box from wall to wall), so that every axis
neighbour and the side walls touch from step 0.

usage: make_dense_box.py OUT.csv [N] [--side M] [--spacing S] [--jitter J] [--margin D]
                         [--per-row K] [--order lattice|morton]
  --spacing, --jitter and --margin are in radii; the jitter is the half-width of a uniform offset
  added to each coordinate.
"""
import argparse
import math


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("n", nargs="?", type=int, default=20000)
    ap.add_argument("--side", type=float, default=0.1, help="box side, m")
    ap.add_argument("--spacing", type=float, default=2.2, help="lattice spacing, radii")
    ap.add_argument("--jitter", type=float, default=0.05, help="jitter half-width, radii")
    ap.add_argument("--margin", type=float, default=1.1, help="wall to the first centres, radii")
    ap.add_argument("--per-row", type=int, default=0, help="particles per row (default: as many as fit)")
    ap.add_argument("--order", choices=("lattice", "morton"), default="lattice",
                    help="row order: lattice (x fastest, then y, then layers) or Z-order as the engine sorts")
    a = ap.parse_args()
    import random

    radius = 0.0015
    spacing = a.spacing * radius
    # The first centres sit `margin` R from the walls; a row holds what fits before the far wall.
    first = radius * a.margin
    per_row = a.per_row or int((a.side - 2 * radius) / spacing)
    if per_row < 1:
        raise SystemExit(f"make_dense_box: side {a.side} m holds no particle")
    rng = random.Random(12345)
    jitter = a.jitter * radius
    points = []
    layer = 0
    while len(points) < a.n:
        for j in range(per_row):
            for i in range(per_row):
                if len(points) == a.n:
                    break
                x = first + spacing * i + rng.uniform(-jitter, jitter)
                y = first + spacing * j + rng.uniform(-jitter, jitter)
                z = first + spacing * layer + rng.uniform(-jitter, jitter)
                points.append((x, y, z))
        layer += 1
    if a.order == "morton":
        points = morton_sorted(points, 2 * radius)
    with open(a.out, "w") as f:
        f.write("x,y,z,vx,vy,vz,radius\n")
        for x, y, z in points:
            f.write(f"{x:.9g},{y:.9g},{z:.9g},0,0,0,{radius}\n")


def spread(v):
    """21 bits -> every third bit (systems/reorder.cpp)."""
    v &= 0x1FFFFF
    v = (v | v << 32) & 0x1F00000000FFFF
    v = (v | v << 16) & 0x1F0000FF0000FF
    v = (v | v << 8) & 0x100F00F00F00F00F
    v = (v | v << 4) & 0x10C30C30C30C30C3
    v = (v | v << 2) & 0x1249249249249249
    return v


def morton_sorted(points, h):
    """The order reorder_particles gives (Z-order over cells of one diameter h from the lowest
    corner, x most significant), so that a short run starts with the storage order a long run
    keeps (the engine reorders every dem.reorder_interval = 2,000 steps, the first at step
    2,000)."""
    lo = [min(p[d] for p in points) for d in range(3)]

    def cell(c, origin):
        return min(max(int(math.floor((c - origin) / h)), 0), 0x1FFFFF)

    keys = [(spread(cell(x, lo[0])) << 2 | spread(cell(y, lo[1])) << 1 | spread(cell(z, lo[2])), k)
            for k, (x, y, z) in enumerate(points)]
    keys.sort()
    return [points[k] for _, k in keys]

if __name__ == "__main__":
    main()
