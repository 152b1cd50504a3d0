#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Pictures of an Elbow gas field (DIR/gas_grid.h5 + the last DIR/gas_NNNNN.h5).

  OUT_plane.png    velocity magnitude on the cell layer nearest to --plane (the bend plane)
  OUT_section.png  secondary flow on the cell layer nearest to --section: in-plane velocity
                   arrows over the axial velocity (the Dean vortices past a bend)

usage: render_gas.py DIR OUT --plane y=0 --section z=0.1 [--snapshot N] [--window a,b,c,d]
"""
import argparse
import glob
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

AXES = {"x": 0, "y": 1, "z": 2}


def load(directory, snapshot):
    grid = h5py.File(os.path.join(directory, "gas_grid.h5"), "r")
    nodes = grid["nodes"][...]
    topo = grid["topology"][...]
    ijk = grid["ijk"][...]
    centres = nodes[topo].mean(axis=1)
    files = sorted(glob.glob(os.path.join(directory, "gas_[0-9]*.h5")))
    if not files:
        raise SystemExit(f"{directory}: no gas snapshots")
    snap = h5py.File(files[snapshot], "r")
    velocity = snap["velocity"][...]
    time = float(np.ravel(snap["time"][...])[0])
    return centres, ijk, velocity, time


def layer(centres, ijk, spec):
    name, value = spec.split("=")
    a = AXES[name]
    value = float(value)
    # The layer of cells whose centres are nearest to the plane.
    d = np.abs(centres[:, a] - value)
    k = ijk[np.argmin(d), a]
    sel = ijk[:, a] == k
    others = [b for b in range(3) if b != a]
    return a, others, sel


def image(ijk, sel, others, values):
    i = ijk[sel][:, others[0]]
    j = ijk[sel][:, others[1]]
    img = np.full((j.max() - j.min() + 1, i.max() - i.min() + 1), np.nan)
    img[j - j.min(), i - i.min()] = values
    return img, i.min(), j.min()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("out")
    ap.add_argument("--plane", required=True)
    ap.add_argument("--section", required=True)
    ap.add_argument("--snapshot", type=int, default=-1)
    ap.add_argument("--window", help="zoom of the plane picture: lo1,hi1,lo2,hi2 [m]")
    args = ap.parse_args()
    centres, ijk, u, time = load(args.dir, args.snapshot)
    names = "xyz"

    a, others, sel = layer(centres, ijk, args.plane)
    speed = np.linalg.norm(u[sel], axis=1)
    img, i0, j0 = image(ijk, sel, others, speed)
    c = centres[sel]
    extent = [c[:, others[0]].min(), c[:, others[0]].max(), c[:, others[1]].min(), c[:, others[1]].max()]
    fig, ax = plt.subplots(figsize=(7, 5.5))
    im = ax.imshow(img, origin="lower", extent=extent, cmap="viridis", interpolation="nearest")
    fig.colorbar(im, ax=ax, label="|u| [m/s]")
    ax.set_xlabel(f"{names[others[0]]} [m]")
    ax.set_ylabel(f"{names[others[1]]} [m]")
    ax.set_title(f"gas velocity magnitude, plane {args.plane}, t = {time:.3g} s")
    ax.set_aspect("equal")
    if args.window:
        lo1, hi1, lo2, hi2 = (float(v) for v in args.window.split(","))
        ax.set_xlim(lo1, hi1)
        ax.set_ylim(lo2, hi2)
    fig.tight_layout()
    fig.savefig(args.out + "_plane.png", dpi=130)

    a, others, sel = layer(centres, ijk, args.section)
    c = centres[sel]
    axial = u[sel][:, a]
    img, i0, j0 = image(ijk, sel, others, axial)
    extent = [c[:, others[0]].min(), c[:, others[0]].max(), c[:, others[1]].min(), c[:, others[1]].max()]
    fig, ax = plt.subplots(figsize=(6, 5.2))
    im = ax.imshow(img, origin="lower", extent=extent, cmap="magma", interpolation="nearest")
    fig.colorbar(im, ax=ax, label=f"axial velocity u_{names[a]} [m/s]")
    ax.quiver(c[:, others[0]], c[:, others[1]], u[sel][:, others[0]], u[sel][:, others[1]],
              color="w", scale=None, width=0.004)
    ax.set_xlabel(f"{names[others[0]]} [m]")
    ax.set_ylabel(f"{names[others[1]]} [m]")
    ax.set_title(f"secondary flow, section {args.section}, t = {time:.3g} s")
    ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(args.out + "_section.png", dpi=130)


if __name__ == "__main__":
    main()
