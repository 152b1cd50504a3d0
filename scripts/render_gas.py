#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Pictures of an Elbow gas field (DIR/gas_grid.h5 + the last DIR/gas_NNNNN.h5).

  OUT_plane.png     velocity magnitude on the cell layer nearest to --plane (the bend plane)
  OUT_section.png   secondary flow on the cell layer nearest to --section: in-plane velocity
                    arrows (with a scale arrow) over the axial velocity (the Dean vortices)
  OUT_pressure.png  the pressure along the pipe: the cross-section mean against the distance
                    s along the centreline (needs the scene: --scene, or the scene_file in
                    DIR/summary.json)

Cells whose centre lies outside the pipe (cut cells of the wall) are left blank.

usage: render_gas.py DIR OUT --plane y=0 --section z=0.1 [--snapshot N] [--window a,b,c,d]
                     [--scene SCENE.toml]
"""
import argparse
import glob
import json
import math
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
    inside = grid["wall_distance"][...].ravel() > 0  # centre inside the pipe
    files = sorted(glob.glob(os.path.join(directory, "gas_[0-9]*.h5")))
    if not files:
        raise SystemExit(f"{directory}: no gas snapshots")
    snap = h5py.File(files[snapshot], "r")
    velocity = snap["velocity"][...]
    pressure = snap["pressure"][...].ravel()
    time = float(np.ravel(snap["time"][...])[0])
    return centres, ijk, inside, velocity, pressure, time


def centreline(scene_path, step=1e-3):
    """Points along the pipe's centreline every `step` m and their arc length s, from the
    scene's [geometry] (the same construction as components/pipe_geometry.cpp)."""
    import tomllib

    with open(scene_path, "rb") as f:
        g = tomllib.load(f)["geometry"]
    point = np.array(g.get("inlet_point", [0.0, 0.0, 0.0]), dtype=float)
    axis = np.array(g.get("inlet_axis", [1.0, 0.0, 0.0]), dtype=float)
    axis /= np.linalg.norm(axis)
    pts, arc, s, bends = [point.copy()], [0.0], 0.0, []
    for seg in g["segment"]:
        if seg["kind"] == "straight":
            n = max(1, int(math.ceil(seg["length"] / step)))
            for k in range(1, n + 1):
                pts.append(point + seg["length"] * k / n * axis)
                arc.append(s + seg["length"] * k / n)
            point, s = pts[-1], arc[-1]
            continue
        turn = np.array(seg["turn"], dtype=float)
        turn -= turn.dot(axis) * axis
        turn /= np.linalg.norm(turn)
        R, angle = float(seg["bend_radius"]), math.radians(float(seg["angle"]))
        centre = point + R * turn
        n = max(1, int(math.ceil(R * angle / step)))
        bends.append((s, s + R * angle))
        for k in range(1, n + 1):
            phi = angle * k / n
            pts.append(centre + R * (-math.cos(phi) * turn + math.sin(phi) * axis))
            arc.append(s + R * phi)
        axis = math.cos(angle) * axis + math.sin(angle) * turn
        point, s = pts[-1], arc[-1]
    return np.array(pts), np.array(arc), bends


def arc_length_of(centres, pts, arc, chunk=4096):
    """s of the centreline point nearest to each cell centre."""
    out = np.empty(len(centres))
    for a in range(0, len(centres), chunk):
        d = ((centres[a:a + chunk, None, :] - pts[None, :, :]) ** 2).sum(axis=2)
        out[a:a + chunk] = arc[np.argmin(d, axis=1)]
    return out


def plot_pressure(centres, inside, pressure, time, scene, png):
    pts, arc, bends = centreline(scene)
    s = arc_length_of(centres[inside], pts, arc)
    p = pressure[inside]
    edges = np.linspace(0.0, arc[-1], max(2, int(arc[-1] / 0.01)) + 1)  # 1 cm bins
    which = np.clip(np.digitize(s, edges) - 1, 0, len(edges) - 2)
    count = np.bincount(which, minlength=len(edges) - 1)
    mean = np.bincount(which, weights=p, minlength=len(edges) - 1) / np.maximum(count, 1)
    mid = 0.5 * (edges[1:] + edges[:-1])
    have = count > 0
    ref = mean[have][-1]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for lo, hi in bends:
        ax.axvspan(lo, hi, color="0.85", lw=0, label="bend" if lo == bends[0][0] else None)
    ax.plot(mid[have], mean[have] - ref, "-", lw=1.5, color="C0")
    ax.set_xlabel("distance along the centreline s [m]  (inlet 0)")
    ax.set_ylabel("p - p(outlet) [Pa]  (cross-section mean)")
    ax.set_title(f"gas pressure along the pipe, t = {time:.3g} s")
    ax.grid(True, alpha=0.3)
    if bends:
        ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=130)


def nice(x):
    """A round number (1, 2 or 5 times a power of ten) near x."""
    if not x > 0:
        return 1.0
    e = 10 ** math.floor(math.log10(x))
    return min((m * e for m in (1, 2, 5, 10)), key=lambda v: abs(v - x))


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
    ap.add_argument("--scene", help="scene file for the pressure plot (default: from summary.json)")
    args = ap.parse_args()
    centres, ijk, inside, u, pressure, time = load(args.dir, args.snapshot)
    names = "xyz"

    a, others, sel = layer(centres, ijk, args.plane)
    speed = np.where(inside[sel], np.linalg.norm(u[sel], axis=1), np.nan)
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
    axial = np.where(inside[sel], u[sel][:, a], np.nan)
    img, i0, j0 = image(ijk, sel, others, axial)
    extent = [c[:, others[0]].min(), c[:, others[0]].max(), c[:, others[1]].min(), c[:, others[1]].max()]
    fig, ax = plt.subplots(figsize=(6, 5.2))
    im = ax.imshow(img, origin="lower", extent=extent, cmap="magma", interpolation="nearest")
    fig.colorbar(im, ax=ax, label=f"axial velocity u_{names[a]} [m/s]")
    ins = inside[sel]
    uu, vv = u[sel][ins][:, others[0]], u[sel][ins][:, others[1]]
    # A fixed arrow scale with a key: an arrow of the reference speed is 1.5 cells long. The
    # key sits in a corner of the picture, outside the pipe (blank there).
    ref = nice(float(np.percentile(np.hypot(uu, vv), 95)) if len(uu) else 1.0)
    cell = float(np.min(np.diff(np.unique(c[:, others[0]])))) if len(c) > 1 else 1.0
    q = ax.quiver(c[ins][:, others[0]], c[ins][:, others[1]], uu, vv, color="w", angles="xy",
                  scale_units="xy", scale=ref / (1.5 * cell), width=0.004)
    ax.quiverkey(q, 0.04, 0.04, ref, f"{ref:g} m/s in-plane", labelpos="E", coordinates="axes",
                 color="k", fontproperties={"size": 8})
    ax.set_xlabel(f"{names[others[0]]} [m]")
    ax.set_ylabel(f"{names[others[1]]} [m]")
    ax.set_title(f"secondary flow, section {args.section}, t = {time:.3g} s")
    ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(args.out + "_section.png", dpi=130)

    scene = args.scene
    summary = os.path.join(args.dir, "summary.json")
    if scene is None and os.path.exists(summary):
        with open(summary) as f:
            scene = json.load(f).get("scene_file")
    if scene and os.path.exists(scene):
        plot_pressure(centres, inside, pressure, time, scene, args.out + "_pressure.png")
    else:
        print("render_gas: no scene file (--scene): pressure plot not written")


if __name__ == "__main__":
    main()
