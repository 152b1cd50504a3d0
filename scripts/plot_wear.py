#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The wear map of each bend: the pipe wall unrolled around it (docs/outputs.md, "Wall wear").

usage: plot_wear.py DIR TITLE

Reads what engine/io/wear_output.cpp writes into DIR/pipe.h5: /cells/finnie_depth_rate,
/cells/oka_depth_rate (m/s), /cells/impact_rate (1/(m^2 s)), /cells/s (m, the cell centre's
arc length), /cells/around_from_outer_wall (deg), and the attributes of /cells: diameter (m),
window (s), around (cells round the pipe), rings (arc lengths, m; band k between rings k and
k + 1, cells band-major) and bends (start and end arc length of each, m). It writes
  DIR/wear_map.png   per bend, from 1 D before it to 3 D after it: the Finnie and Oka depth
                     rates (mm/year) and the impact rate, against the distance along the
                     centreline from the bend's start (in D) and the angle round the pipe from
                     the bend's outer wall; the bend's ends dashed, each model's hotspot (the
                     cell of the largest depth rate, as summary.json's) circled.

Run it with a Python that has matplotlib and h5py (Debian: /usr/bin/python3 with
python3-matplotlib and python3-h5py).
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SECONDS_PER_YEAR = 365.25 * 24 * 3600


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out, title = sys.argv[1], sys.argv[2]
    with h5py.File(os.path.join(out, "pipe.h5"), "r") as f:
        if "cells" not in f:
            sys.exit("plot_wear.py: pipe.h5 holds no wear data")
        g = f["cells"]
        c = {k: g[k][()].ravel() for k in
             ("finnie_depth_rate", "oka_depth_rate", "impact_rate", "impacts", "s",
              "around_from_outer_wall")}
        D = float(g.attrs["diameter"][0])
        around = int(g.attrs["around"][0])
        rings = g.attrs["rings"]
        window = g.attrs["window"]
        bends = g.attrs["bends"].reshape(-1, 2) if "bends" in g.attrs else np.zeros((0, 2))
    if len(bends) == 0:
        sys.exit("plot_wear.py: the pipe has no bend to map")
    panels = (("finnie_depth_rate", "Finnie depth rate [mm/year]", 1e3 * SECONDS_PER_YEAR),
              ("oka_depth_rate", "Oka depth rate [mm/year]", 1e3 * SECONDS_PER_YEAR),
              ("impact_rate", "impacts [1/(m$^2$ s)]", 1.0))
    fig, axes = plt.subplots(len(bends), 3, figsize=(15, 3.6 * len(bends)), squeeze=False)
    bands = len(rings) - 1
    grid = {k: v.reshape(bands, around) for k, v in c.items()}
    for row, (s0, s1) in enumerate(bends):
        near = np.nonzero((rings[1:] > s0 - D) & (rings[:-1] < s1 + 3 * D))[0]
        # each band's cells in order of their angle from the outer wall (the same order in
        # every band near one bend: their outer wall is that bend's)
        order = np.argsort(grid["around_from_outer_wall"][near], axis=1)
        angles = np.take_along_axis(grid["around_from_outer_wall"][near], order, axis=1)[0]
        y = np.concatenate(([angles[0] - 180.0 / around], angles + 180.0 / around))
        x = (rings[near[0]:near[-1] + 2] - s0) / D
        for col, (key, label, scale) in enumerate(panels):
            ax = axes[row][col]
            v = np.take_along_axis(grid[key][near], order, axis=1) * scale
            mesh = ax.pcolormesh(x, y, v.T, cmap="inferno", shading="flat")
            fig.colorbar(mesh, ax=ax, label=label)
            for edge in (0.0, (s1 - s0) / D):
                ax.axvline(edge, color="0.6", ls="--", lw=0.8)
            if col < 2 and c[key].max() > 0:
                hot = int(np.argmax(c[key]))
                if hot // around in near:
                    ax.plot((c["s"][hot] - s0) / D, c["around_from_outer_wall"][hot], "o",
                            ms=12, mfc="none", mec="cyan", mew=1.5)
            ax.set_xlabel(f"along the centreline from the start of bend {row + 1} [D]")
            ax.set_ylabel("round the pipe from the outer wall [deg]")
            ax.set_ylim(-180, 180)
            ax.set_yticks(range(-180, 181, 90))
    fig.suptitle(f"{title}: wall wear from t = {window[0]:g} to {window[1]:g} s "
                 f"({int(c['impacts'].sum())} impacts; bend between the dashed lines, hotspot "
                 "circled)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "wear_map.png"), dpi=110)


if __name__ == "__main__":
    main()
