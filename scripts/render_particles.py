#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A picture of the particles of an Elbow snapshot file, coloured by speed.

usage: render_particles.py H5 PNG [--snapshot -1] [--plane auto|xz|xy|yz] [--no-zoom]

H5 is an Elbow particle file (/snapshots/NNNNNN/{position, velocity, radius, id}, attribute
time; the file attribute "elbow_config" holds the resolved scene). The particles are
projected on a coordinate plane (auto: the bend plane of the scene's pipe, else xz) and drawn
to scale (at least 1.8 points wide), fastest on top. When the scene has a pipe
([geometry] and [[geometry.segment]]), its outline is drawn from the same analytic
description the engine uses, and a second panel zooms on the last bend.

--snapshot picks a snapshot by index (Python style: -1 is the last, 0 the first).
Needs h5py, numpy and matplotlib (Debian: /usr/bin/python3 with python3-h5py and
python3-matplotlib).
"""
import argparse
import math
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

AXES = {"x": 0, "y": 1, "z": 2}


# --- scene ---------------------------------------------------------------------------

def parse_config(text):
    """The resolved scene (flat dotted keys plus [[array]] tables) as nested dicts."""
    import tomllib

    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        pass
    # Tolerant fallback: one 'key = value' per line, [[name]] opens an array element.
    root, current = {}, None
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("[[") and line.endswith("]]"):
            node = root
            parts = line[2:-2].strip().split(".")
            for p in parts[:-1]:
                node = node.setdefault(p, {})
            current = {}
            node.setdefault(parts[-1], []).append(current)
            continue
        if "=" not in line:
            continue
        key, value = (s.strip() for s in line.split("=", 1))
        try:
            value = tomllib.loads(f"v = {value}")["v"]
        except tomllib.TOMLDecodeError:
            continue
        node = current if current is not None else root
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    return root


def unit(v):
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


def centreline(config, samples_per_metre=400):
    """(points (K,3), tangents (K,3), radius, bends, arc lengths (K,)) of the pipe, or None."""
    geometry = config.get("geometry")
    if not isinstance(geometry, dict) or "diameter" not in geometry:
        return None
    segments = geometry.get("segment") or []
    if not segments:
        return None
    radius = 0.5 * float(geometry["diameter"])
    point = np.asarray(geometry.get("inlet_point", [0.0, 0.0, 0.0]), dtype=float)
    axis = unit(geometry.get("inlet_axis", [1.0, 0.0, 0.0]))
    pts, tans, arcs, bends = [point.copy()], [axis.copy()], [0.0], []
    s0 = 0.0
    for seg in segments:
        if seg.get("kind") == "bend":
            rb = float(seg["bend_radius"])
            angle = math.radians(float(seg["angle"]))
            turn = np.asarray(seg["turn"], dtype=float)
            turn = unit(turn - turn.dot(axis) * axis)
            centre = point + rb * turn
            k = max(16, int(samples_per_metre * rb * angle * 4))
            for th in np.linspace(0.0, angle, k + 1)[1:]:
                pts.append(centre + rb * (-math.cos(th) * turn + math.sin(th) * axis))
                tans.append(math.cos(th) * axis + math.sin(th) * turn)
                arcs.append(s0 + rb * th)
            bends.append({"centre": centre, "normal": unit(np.cross(axis, turn)),
                          "radius": rb, "s_begin": s0, "s_end": s0 + rb * angle})
            s0 += rb * angle
            point = pts[-1].copy()
            axis = unit(tans[-1])
        else:
            length = float(seg["length"])
            k = max(2, int(samples_per_metre * length))
            for t in np.linspace(0.0, length, k + 1)[1:]:
                pts.append(point + t * axis)
                tans.append(axis.copy())
                arcs.append(s0 + t)
            s0 += length
            point = pts[-1].copy()
    return np.array(pts), np.array(tans), radius, bends, np.array(arcs)


def auto_plane(pipe):
    if pipe is None or not pipe[3]:
        return "xz"
    normal = np.abs(pipe[3][-1]["normal"])
    drop = int(np.argmax(normal))
    return {0: "yz", 1: "xz", 2: "xy"}[drop]


# --- drawing -------------------------------------------------------------------------

def ring(c, t, radius, ia, ib, k=97):
    """The pipe's cross-section circle at centre c, tangent t, projected on (ia, ib)."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(t[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = unit(np.cross(t, helper))
    e2 = np.cross(t, e1)
    phi = np.linspace(0.0, 2.0 * math.pi, k)
    pts = c + radius * (np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2)
    return pts[:, [ia, ib]]


def draw_pipe(ax, pipe, ia, ib, ic):
    pts, tans, radius = pipe[0], pipe[1], pipe[2]
    # Silhouette: the centreline offset by +-radius perpendicular to its projected tangent
    # (exact where the view plane holds the tangent, as on the bend plane). Where the pipe
    # runs along the view direction it is seen end-on: its cross-section circle is drawn.
    tp = tans[:, [ia, ib]]
    tn = np.linalg.norm(tp, axis=1)
    ok = tn > 0.3
    m = np.zeros_like(tp)
    m[ok] = np.stack([-tp[ok, 1], tp[ok, 0]], axis=1) / tn[ok, None]
    cp = pts[:, [ia, ib]]
    for sign in (1.0, -1.0):
        edge = cp + sign * radius * m
        edge[~ok] = np.nan
        ax.plot(edge[:, 0], edge[:, 1], color="0.25", lw=0.9, zorder=1)
    end_on = np.flatnonzero(~ok)
    if len(end_on):
        runs = np.split(end_on, np.flatnonzero(np.diff(end_on) > 1) + 1)
        for run in runs:
            k = run[np.argmin(tn[run])]
            circle = ring(pts[k], tans[k], radius, ia, ib)
            ax.plot(circle[:, 0], circle[:, 1], color="0.25", lw=0.9, zorder=1)
    centre = cp.copy()
    centre[~ok] = np.nan
    ax.plot(centre[:, 0], centre[:, 1], color="0.6", lw=0.5, ls=(0, (6, 4)), zorder=1)
    for k in (0, -1):  # the open inlet and outlet faces
        if ok[k]:
            face = np.array([cp[k] + radius * m[k], cp[k] - radius * m[k]])
            ax.plot(face[:, 0], face[:, 1], color="0.25", lw=0.9, ls=":", zorder=1)


def marker_area(ax, fig, radius):
    """Scatter area (points^2) of a sphere of the given radius drawn to scale."""
    x0, x1 = ax.get_xlim()
    width_pts = ax.get_window_extent().width * 72.0 / fig.dpi
    pts_per_m = width_pts / (x1 - x0)
    return np.maximum(2.0 * radius * pts_per_m, 1.8) ** 2


def draw_particles(ax, fig, pos, speed, radius, ia, ib, ic, norm, cmap):
    order = np.argsort(speed, kind="stable")  # fastest on top
    return ax.scatter(pos[order, ia], pos[order, ib], s=marker_area(ax, fig, radius[order]),
                      c=speed[order], cmap=cmap, norm=norm, linewidths=0, zorder=2)


def set_limits(ax, lo, hi, pad):
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("h5")
    ap.add_argument("png")
    ap.add_argument("--snapshot", type=int, default=-1, help="snapshot index (default -1: last)")
    ap.add_argument("--plane", choices=["auto", "xz", "xy", "yz"], default="auto")
    ap.add_argument("--no-zoom", action="store_true", help="no second panel on the bend")
    args = ap.parse_args(argv[1:])

    with h5py.File(args.h5, "r") as f:
        names = sorted(f["snapshots"].keys())
        if not names:
            print(f"render_particles: {args.h5} has no snapshots", file=sys.stderr)
            return 1
        try:
            name = names[args.snapshot]
        except IndexError:
            print(f"render_particles: snapshot {args.snapshot} out of range "
                  f"({len(names)} snapshots)", file=sys.stderr)
            return 1
        g = f["snapshots"][name]
        time = float(g.attrs["time"])
        pos = np.asarray(g["position"], dtype=float).reshape(-1, 3)
        vel = np.asarray(g["velocity"], dtype=float).reshape(-1, 3)
        radius = np.asarray(g["radius"], dtype=float).reshape(-1)
        config_text = f.attrs.get("elbow_config", b"")
    if isinstance(config_text, bytes):
        config_text = config_text.decode("utf-8", "replace")
    try:
        config = parse_config(str(config_text))
    except Exception as e:  # a picture without the outline is still a picture
        print(f"render_particles: scene not readable ({e!r}); no pipe outline", file=sys.stderr)
        config = {}
    pipe = None
    try:
        pipe = centreline(config)
    except (KeyError, TypeError, ValueError) as e:
        print(f"render_particles: pipe not drawable ({e!r})", file=sys.stderr)
    plane = auto_plane(pipe) if args.plane == "auto" else args.plane
    ia, ib = AXES[plane[0]], AXES[plane[1]]
    ic = 3 - ia - ib
    speed = np.linalg.norm(vel, axis=1) if len(vel) else np.zeros(0)
    scene_name = config.get("scene", {}).get("name", "") if isinstance(config.get("scene"), dict) else ""

    # Extent: the pipe if there is one, else the particles.
    if pipe is not None:
        ext = np.concatenate([pipe[0][:, [ia, ib]] - pipe[2], pipe[0][:, [ia, ib]] + pipe[2]])
        lo, hi = ext.min(axis=0), ext.max(axis=0)
        pad = 0.3 * pipe[2]
    elif len(pos):
        lo, hi = pos[:, [ia, ib]].min(axis=0), pos[:, [ia, ib]].max(axis=0)
        pad = 0.05 * max(1e-6, float((hi - lo).max()))
    else:
        lo, hi, pad = np.zeros(2), np.ones(2), 0.0

    # Zoom on the last bend: the pipe from 1.5 D before it to 1.5 D after it.
    zoom = None
    if pipe is not None and pipe[3] and not args.no_zoom:
        bend, r = pipe[3][-1], pipe[2]
        near = (pipe[4] >= bend["s_begin"] - 3.0 * r) & (pipe[4] <= bend["s_end"] + 3.0 * r)
        cp = pipe[0][near][:, [ia, ib]]
        zlo, zhi = cp.min(axis=0) - 1.15 * r, cp.max(axis=0) + 1.15 * r
        if float((hi - lo).max()) > 2.5 * float((zhi - zlo).max()):
            zoom = (zlo, zhi)

    # Panels of equal height, each to scale.
    span = hi - lo + 2 * pad
    aspect = span[1] / span[0]
    if aspect >= 1.0:
        height = 7.5
        main_w = max(2.0, height / aspect)
    else:
        main_w = 10.0
        height = max(2.5, main_w * aspect)
    widths = [main_w]
    if zoom is not None:
        zspan = zoom[1] - zoom[0]
        widths.append(min(12.0, height * zspan[0] / zspan[1]))
    fig, axes = plt.subplots(1, len(widths), figsize=(sum(widths) + 1.2 * len(widths) + 1.2, height + 1.0),
                             gridspec_kw={"width_ratios": widths}, squeeze=False,
                             layout="constrained")
    axes = list(axes[0])
    vmax = float(np.percentile(speed, 99.5)) if len(speed) else 1.0
    norm = matplotlib.colors.Normalize(vmin=0.0, vmax=max(vmax, 1e-6))
    cmap = plt.get_cmap("turbo")
    panels = [(axes[0], lo, hi, pad)]
    if zoom is not None:
        panels.append((axes[1], zoom[0], zoom[1], 0.0))
    for a, plo, phi_, ppad in panels:
        if pipe is not None:
            draw_pipe(a, pipe, ia, ib, ic)
        set_limits(a, plo, phi_, ppad)
        a.set_xlabel(f"{plane[0]} [m]")
        a.set_ylabel(f"{plane[1]} [m]")
        a.tick_params(labelsize=8)
    if zoom is not None:
        axes[1].set_title("last bend, particles to scale", fontsize=9)
        axes[0].add_patch(plt.Rectangle(zoom[0], *(zoom[1] - zoom[0]), fill=False, ec="k",
                                        lw=0.6, ls="--", zorder=3))
    cb = fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), ax=axes,
                      shrink=0.8, pad=0.02)
    cb.set_label("particle speed [m/s]")
    title = f"{scene_name + ': ' if scene_name else ''}t = {time:.3g} s, {len(pos)} particles"
    title += f" (projected on {plane})"
    fig.suptitle(title, fontsize=10)
    if len(pos):
        fig.canvas.draw()  # final layout first: marker sizes follow the axes' scale
        for a, *_ in panels:
            draw_particles(a, fig, pos, speed, radius, ia, ib, ic, norm, cmap)
    fig.savefig(args.png, dpi=150)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
