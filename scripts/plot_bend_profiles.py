#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Axial gas velocity across the outlet leg of the H-V bend at 1, 3, 5 and 10 D past the bend,
along the bend plane (inner -> outer wall) and across it (side to side), from an Elbow gas
run, beside a reference CSV (station_D,line,coordinate_m,r_over_D,u_axial_m_s). Prints the
mean |u - u_ref| / U per station (both lines, the reference points kept by --trim), and with
--secondary the mean in-plane speed over cross-sections 0.5-8 D past the bend on the
reference's lattice (1 mm squares within 0.98 R), beside a reference secondary.csv.

usage: plot_bend_profiles.py DIR OUT.png [--reference CSV] [--csv OUT.csv]
                             [--secondary [REF_SECONDARY_CSV]]
The H-V geometry of scenes/hv_bend_gas.toml: outlet leg axis x = 0.55, y = 0, flow +z,
bend exit at z = 0.05, inner wall x = 0.525, outer wall x = 0.575, D = 0.05 m.
"""
import argparse
import csv
import glob
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

D, XA, Z_EXIT = 0.05, 0.55, 0.05
STATIONS = (1, 3, 5, 10)
SECONDARY_STATIONS = (0.5, 1, 2, 4, 8)
U0 = 11.9


def load(directory):
    grid = h5py.File(os.path.join(directory, "gas_grid.h5"), "r")
    nodes, topo, ijk = grid["nodes"][...], grid["topology"][...], grid["ijk"][...]
    files = sorted(glob.glob(os.path.join(directory, "gas_[0-9]*.h5")))
    if not files:
        raise SystemExit(f"{directory}: no gas snapshots")
    snap = h5py.File(files[-1], "r")
    corner = nodes[topo[:, 0]]
    h = float(np.abs(nodes[topo[0, 6]] - nodes[topo[0, 0]])[0])
    origin = (corner - ijk * h).mean(axis=0)
    index = {tuple(c): n for n, c in enumerate(ijk)}
    return origin, h, index, snap["velocity"][...], float(np.ravel(snap["time"][...])[0])


def sample(origin, h, index, vel, p):
    """Trilinear interpolation of the cell-centre velocity over the stored cells."""
    f = (np.asarray(p) - origin) / h - 0.5
    i0 = np.floor(f).astype(int)
    w = f - i0
    acc, wsum = np.zeros(3), 0.0
    for corner in range(8):
        o = np.array([(corner >> d) & 1 for d in range(3)])
        n = index.get(tuple(i0 + o))
        if n is None:
            continue
        wt = np.prod(np.where(o == 1, w, 1 - w))
        acc += wt * vel[n]
        wsum += wt
    return acc / wsum if wsum > 0 else np.full(3, np.nan)


def elbow_profiles(directory, points=41):
    origin, h, index, vel, time = load(directory)
    rows = []
    for s in STATIONS:
        z = Z_EXIT + s * D
        for line in ("bend_plane", "side"):
            for r in np.linspace(0.02, 0.98, points):
                p = (XA - D / 2 + r * D, 0.0, z) if line == "bend_plane" else (XA, -D / 2 + r * D, z)
                rows.append((s, line, r, sample(origin, h, index, vel, p)[2]))
    return rows, time


def secondary_flow(directory, spacing=0.001, rmax=0.98):
    """Mean in-plane speed |(u_x, u_y)| over each cross-section, on the reference's lattice."""
    origin, h, index, vel, _ = load(directory)
    n = int(D / 2 / spacing)
    out = []
    for s in SECONDARY_STATIONS:
        z = Z_EXIT + s * D
        speeds = []
        for i in range(-n, n + 1):
            for j in range(-n, n + 1):
                x, y = (i + 0.5) * spacing, (j + 0.5) * spacing
                if x * x + y * y > (rmax * D / 2) ** 2:
                    continue
                v = sample(origin, h, index, vel, (XA + x, y, z))
                if np.all(np.isfinite(v)):
                    speeds.append(np.hypot(v[0], v[1]))
        out.append((s, float(np.mean(speeds))))
    return out


def profile_errors(rows, ref):
    """Mean |u - u_ref| / U per station: Elbow interpolated to the reference's r/D."""
    out = []
    for s in STATIONS:
        errs = []
        for line in ("bend_plane", "side"):
            e = sorted((r, u) for ss, ll, r, u in rows if ss == s and ll == line)
            q = [(r, u) for ss, ll, r, u in ref if ss == s and ll == line]
            if not e or not q:
                continue
            er, eu = np.array(e).T
            for r, u in q:
                errs.append(abs(np.interp(r, er, eu) - u) / U0)
        if errs:
            out.append((s, float(np.mean(errs)), len(errs)))
    return out


def read_reference(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            rows.append((int(float(r["station_D"])), r["line"], float(r["r_over_D"]), float(r["u_axial_m_s"])))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("out")
    ap.add_argument("--reference")
    ap.add_argument("--reference-label", default="OpenFOAM k-epsilon, body-fitted")
    ap.add_argument("--label", default="Elbow (5 mm cut cells)")
    ap.add_argument("--csv")
    ap.add_argument("--secondary", nargs="?", const="",
                    help="also the secondary flow; optionally beside a reference secondary.csv")
    ap.add_argument("--trim", type=float, default=0.0,
                    help="drop reference points within this r/D of a wall (e.g. a solver whose "
                         "sampling runs linearly to zero across its first cell)")
    a = ap.parse_args()
    rows, time = elbow_profiles(a.dir)
    ref = read_reference(a.reference) if a.reference else []
    ref = [r for r in ref if a.trim <= r[2] <= 1.0 - a.trim]
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("station_D,line,r_over_D,u_axial_m_s\n")
            for s, line, r, u in rows:
                f.write(f"{s},{line},{r:.4f},{u:.5f}\n")
    for s, err, npts in profile_errors(rows, ref):
        print(f"{s:g} D: mean |u - u_ref| / U = {err:.3f} ({npts} points)")
    if a.secondary is not None:
        refsec = {}
        if a.secondary:
            with open(a.secondary) as f:
                refsec = {float(r["station_D"]): float(r["mean_inplane_over_U"]) for r in csv.DictReader(f)}
        for s, m in secondary_flow(a.dir):
            ref_txt = f", reference {refsec[s]:.3f}" if s in refsec else ""
            print(f"{s:g} D: mean in-plane speed / U = {m / U0:.3f}{ref_txt}")
    fig, axes = plt.subplots(2, len(STATIONS), figsize=(16, 6.5), sharey=True)
    for col, s in enumerate(STATIONS):
        for row, (line, xlabel) in enumerate((("bend_plane", "inner wall -> outer wall (r/D)"),
                                             ("side", "side wall -> side wall (r/D)"))):
            ax = axes[row][col]
            e = [(r, u) for ss, ll, r, u in rows if ss == s and ll == line]
            ax.plot([r for r, _ in e], [u for _, u in e], "o-", ms=3, label=a.label)
            q = [(r, u) for ss, ll, r, u in ref if ss == s and ll == line]
            if q:
                ax.plot([r for r, _ in q], [u for _, u in q], "k--", label=a.reference_label)
            ax.set_title(f"{s} D past the bend, {'bend plane' if line == 'bend_plane' else 'across it'}")
            ax.set_xlabel(xlabel)
            ax.grid(alpha=0.3)
            if col == 0:
                ax.set_ylabel("axial gas velocity [m/s]")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(f"H-V bend, gas only, 11.9 m/s, t = {time:.2f} s")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
