#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Plots of Elbow's cross-section probes, shaped like Du et al. 2015 Figs. 6-9.

usage: plot_probes.py DIR TITLE

Reads what engine/io/probe_output.cpp writes:
  DIR/probes.csv            probe,station_D,bin,xi_lo,xi_hi,mass_percent,mean_speed_m_s,
                            mean_axial_velocity_m_s,crossings_total,window_start_s,window_end_s,
                            gas_axial_velocity_m_s,solids_volume_fraction
                            (blank speed: empty bin; blank window end: end of the run)
  DIR/probe_map_NAME.csv    '#' comment, then rows inner (0) -> outer (1) wall, columns
                            binormal -0.5 -> 0.5 D, mass percent per cell
and writes
  DIR/probes_distribution.png    % of the particle mass flux per bin, one line per station
  DIR/probes_velocity.png        mean particle speed per bin, one line per station (coupled
                                 runs: the gas velocity along the axis dashed beside it)
  DIR/probe_map_NAME.png         2D cross-section map on the pipe disk (inner wall marked)
  DIR/probes_mean_velocity.png   mass-weighted mean speed against station (>= 4 stations)
  DIR/probes_by_size.png         with a size distribution (DIR/probes_by_size.csv): one panel
                                 per probe, each size class's mass profile across the pipe

Stations without crossings are listed as such and left out of the lines; the script still
exits 0 and writes every plot it has data for. Run it with a Python that has matplotlib
(Debian: /usr/bin/python3 with python3-matplotlib).

Stations are s/D, the distance downstream of the bend exit in pipe diameters (the paper's
x/D or y/D, whichever axis the outlet leg runs along). The coordinate across the pipe is
xi, from the bend's inner wall (0) to its outer wall (1). If the scene file
scenes/TITLE.toml (next to this script's directory) is found, maps are turned so that "up"
(against gravity) is up and the plots say whether xi runs vertically. Every plot states the
probes' averaging window.
"""
import csv
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Wedge  # noqa: E402

DPI = 130


def _float(text):
    text = (text or "").strip()
    if not text:
        return math.nan
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_stations(path):
    """Probes in file order: name -> dict(station, crossings, xi_lo, xi_hi, pct, speed, axial)."""
    stations = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            name = row["probe"]
            station = row.get("station_D", row.get("station_xD"))  # older files: station_xD
            s = stations.setdefault(name, {"name": name, "station": _float(station),
                                           "crossings": 0, "bins": [],
                                           "window": (_float(row.get("window_start_s")),
                                                      _float(row.get("window_end_s")))})
            crossings = _float(row.get("crossings_total"))
            s["crossings"] = 0 if math.isnan(crossings) else int(crossings)
            s["bins"].append((int(row["bin"]), _float(row["xi_lo"]), _float(row["xi_hi"]),
                              _float(row["mass_percent"]), _float(row["mean_speed_m_s"]),
                              _float(row["mean_axial_velocity_m_s"]),
                              _float(row.get("gas_axial_velocity_m_s"))))
    for s in stations.values():
        s["bins"].sort()
        s["xi"] = [0.5 * (b[1] + b[2]) for b in s["bins"]]
        s["edges"] = [b[1] for b in s["bins"]] + [s["bins"][-1][2]] if s["bins"] else []
        s["pct"] = [b[3] for b in s["bins"]]
        s["speed"] = [b[4] for b in s["bins"]]
        s["axial"] = [b[5] for b in s["bins"]]
        s["gas"] = [b[6] for b in s["bins"]]
    return list(stations.values())


def read_map(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            rows.append([_float(v) for v in line.split(",")])
    width = max((len(r) for r in rows), default=0)
    return [r + [math.nan] * (width - len(r)) for r in rows]


# --- orientation from the scene file (optional) --------------------------------------

def _norm(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v] if n > 0 else list(v)


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def scene_frame(title):
    """(outlet axis, radial, binormal, up) of the last bend from scenes/TITLE.toml, or None."""
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        return None
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(here, "..", "scenes", f"{title}.toml")
    try:
        with open(path, "rb") as f:
            scene = tomllib.load(f)
        geometry = scene["geometry"]
        axis = _norm([float(c) for c in geometry.get("inlet_axis", [1.0, 0.0, 0.0])])
        radial = None
        for seg in geometry.get("segment", []):
            if seg.get("kind") != "bend":
                continue
            turn = [float(c) for c in seg["turn"]]
            turn = _norm([t - _dot(turn, axis) * a for t, a in zip(turn, axis)])
            angle = math.radians(float(seg["angle"]))
            # centre = start + R turn; radial (centre -> point) = -cos(a) turn + sin(a) axis
            radial = [-math.cos(angle) * t + math.sin(angle) * a for t, a in zip(turn, axis)]
            axis = [math.cos(angle) * a + math.sin(angle) * t for t, a in zip(turn, axis)]
        if radial is None:
            return None
        gravity = [float(c) for c in scene.get("scene", {}).get("gravity", [0.0, 0.0, -9.81])]
        up = _norm([-g for g in gravity]) if any(gravity) else [0.0, 0.0, 1.0]
        return axis, _norm(radial), _cross(axis, radial), up
    except (OSError, KeyError, TypeError, ValueError, tomllib.TOMLDecodeError):
        return None


class Labels:
    def __init__(self, title):
        frame = scene_frame(title)
        self.station = "s/D"
        self.binormal_sign = 1.0
        self.binormal_name = "binormal (axis x radial) / D"
        self.radial_vertical = False
        if frame is None:
            return
        axis, radial, binormal, up = frame
        vertical = lambda v: abs(_dot(v, up)) > 0.9  # noqa: E731
        self.radial_vertical = vertical(radial)
        if vertical(binormal):
            self.binormal_sign = 1.0 if _dot(binormal, up) > 0 else -1.0
            self.binormal_name = "height / D (up)"
        else:
            self.binormal_name = "across the bend plane / D"

    def station_label(self, s):
        return f"{self.station} = {s['station']:g}"

    def across_label(self):
        runs = ", vertical" if self.radial_vertical else ""
        return f"xi across the pipe{runs}  (0 = inner wall of the bend, 1 = outer wall)"


def window_text(stations):
    """The averaging window(s) of the probes, for plot titles."""
    windows = sorted({s.get("window", (math.nan, math.nan)) for s in stations})
    parts = []
    for lo, hi in windows:
        if math.isnan(lo):
            continue
        parts.append(f"t = {lo:g} s to {'end' if math.isnan(hi) else f'{hi:g} s'}")
    return "averaged over " + "; ".join(parts) if parts else "averaging window not recorded"


# --- plots ---------------------------------------------------------------------------

def _no_data_note(ax, empty, labels):
    if empty:
        names = ", ".join(labels.station_label(s) for s in empty)
        ax.text(0.99, 0.99, f"no crossings: {names}", transform=ax.transAxes, ha="right",
                va="top", fontsize=8, color="0.4")


def _legend(ax, fig, count):
    """Inside for a few stations, to the right of the axes for many."""
    if count <= 5:
        ax.legend(fontsize=8, loc="upper left")
    else:
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)


def _line_styles(n):
    """Distinct colours for a few stations; a sequence (upstream dark) for many."""
    markers = "osD^v<>ph*"
    if n <= 4:
        cmap = plt.get_cmap("tab10")
        return [(cmap(i), markers[i]) for i in range(n)]
    cmap = plt.get_cmap("viridis")
    return [(cmap(0.9 * i / max(1, n - 1)), markers[i % len(markers)]) for i in range(n)]


def _by_station(stations):
    return sorted(stations, key=lambda s: (s["station"], s["name"]))


def _plot_profiles(stations, labels, png, key, line_label, ylabel, y_floor, title,
                   before_legend=None, note=None):
    """One line per station of s[key] across the pipe (the frame of Figs. 6-7)."""
    stations = _by_station(stations)
    many = len(stations) > 5
    fig, ax = plt.subplots(figsize=(8.4 if many else 6.4, 4.6), layout="constrained")
    have = [s for s in stations if s["crossings"] > 0]
    empty = [s for s in stations if s["crossings"] == 0]
    top = 0.0
    for s, (colour, marker) in zip(have, _line_styles(len(have))):
        ax.plot(s["xi"], s[key], marker=marker, ms=5, lw=1.6, color=colour, label=line_label(s))
        top = max(top, max((p for p in s[key] if not math.isnan(p)), default=0.0))
    if have:
        if before_legend:  # may draw more and return the top of what it drew
            top = max(top, before_legend(ax, have) or 0.0)
        _legend(ax, fig, len(have))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, max(y_floor, 1.12 * top))
    ax.set_xlabel(labels.across_label())
    ax.set_ylabel(ylabel)
    ax.set_title(f"{title}\n{window_text(stations)}", fontsize=10)
    ax.grid(True, alpha=0.3)
    if note:
        ax.text(0.01, 0.01, note, transform=ax.transAxes, fontsize=7, color="0.4", va="bottom")
    _no_data_note(ax, empty, labels)
    save_figure(fig, png)


def round_pipe_uniform(bins):
    """Per cent of a round pipe's cross-section in each of `bins` equal strips across its
    diameter: what a uniform spread of particles gives each bin of the distribution (10
    bins: 5.2, 9.0, 11.0, 12.1, 12.6 % and mirrored), not 100 / bins."""
    def strip(u):  # area of the disc left of the chord at u = x / R, in units of R^2
        u = max(-1.0, min(1.0, u))
        return u * math.sqrt(1.0 - u * u) + math.asin(u)
    edges = [-1.0 + 2.0 * k / bins for k in range(bins + 1)]
    return [100.0 * (strip(edges[k + 1]) - strip(edges[k])) / math.pi for k in range(bins)]


def uniform_stairs(ax, bins, color="0.5"):
    """The round pipe's uniform distribution as steps over the bins."""
    shares = round_pipe_uniform(bins)
    ax.stairs(shares, [k / bins for k in range(bins + 1)], color=color, ls=":", lw=1,
              label="uniform spread (area share)")


def plot_distribution(stations, labels, title, png):
    def uniform_line(ax, have):
        uniform_stairs(ax, len(have[0]["xi"]))

    _plot_profiles(stations, labels, png, "pct",
                   lambda s: f"{labels.station_label(s)}  ({s['crossings']} crossings)",
                   "particle mass flux per bin [%]", 10.0,
                   f"{title}: particle distribution (cf. Du et al. 2015, Figs. 6a/7a)",
                   before_legend=uniform_line)


def plot_velocity(stations, labels, title, png):
    def gas_lines(ax, have):  # a coupled run: the gas the particles see, dashed, same colour
        drawn = False
        for s, (colour, _) in zip(have, _line_styles(len(have))):
            if any(not math.isnan(v) for v in s["gas"]):
                ax.plot(s["xi"], s["gas"], ls="--", lw=1.0, color=colour)
                drawn = True
        if not drawn:
            return None
        ax.plot([], [], ls="--", lw=1.0, color="0.3", label="gas along the axis (dashed)")
        return max(v for s in have for v in s["gas"] if not math.isnan(v))

    _plot_profiles(stations, labels, png, "speed", labels.station_label,
                   "mean speed [m/s]", 1.0,
                   f"{title}: particle velocity (cf. Du et al. 2015, Figs. 6b/7b)",
                   before_legend=gas_lines,
                   note="mass-weighted mean |v| of crossing particles; empty bins blank")


def mean_speed(s):
    """Mass-weighted mean speed over the bins with data (mass_percent is the weight)."""
    num = den = 0.0
    for p, v in zip(s["pct"], s["speed"]):
        if p > 0 and not math.isnan(v):
            num += p * v
            den += p
    return num / den if den > 0 else math.nan


def plot_mean_velocity(stations, labels, title, png):
    pts = sorted((s["station"], mean_speed(s)) for s in stations if s["crossings"] > 0)
    pts = [(x, v) for x, v in pts if not math.isnan(v)]
    empty = [s for s in stations if s["crossings"] == 0]
    fig, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    if pts:
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", lw=1.6, ms=5, color="C0")
        low = min(pts, key=lambda p: p[1])
        ax.annotate(f"min {low[1]:.3g} m/s\nat {labels.station} = {low[0]:g}", low,
                    textcoords="offset points", xytext=(0, -28), ha="center", fontsize=8)
        ax.set_ylim(0, 1.15 * max(p[1] for p in pts))
    ax.set_xlabel(f"station {labels.station}: pipe diameters downstream of the bend exit")
    ax.set_ylabel("mass-weighted mean particle speed [m/s]")
    ax.set_title(f"{title}: mean particle velocity along the outlet leg (cf. Fig. 9)\n"
                 f"{window_text(stations)}", fontsize=10)
    ax.grid(True, alpha=0.3)
    _no_data_note(ax, empty, labels)
    save_figure(fig, png)


def plot_map(grid, station, labels, title, png):
    import numpy as np

    values = np.array(grid, dtype=float)  # [radial row][binormal column]
    nr, nc = values.shape
    # Horizontal: radial, inner wall (-0.5) -> outer wall (+0.5). Vertical: binormal, flipped
    # where needed so that "up" is up.
    u_edges = np.linspace(-0.5, 0.5, nr + 1)
    w_edges = np.linspace(-0.5, 0.5, nc + 1) * labels.binormal_sign
    data = values.T  # rows: binormal, columns: radial
    if labels.binormal_sign < 0:
        w_edges = w_edges[::-1]
        data = data[::-1, :]
    # Cells are clipped to the pipe disk below (no masking: edge cells stay whole inside).
    masked = np.ma.masked_invalid(data)

    fig, ax = plt.subplots(figsize=(5.8, 4.6), layout="constrained")
    vmax = float(masked.max()) if masked.count() and masked.max() > 0 else 1.0
    mesh = ax.pcolormesh(u_edges, w_edges, masked, cmap="jet", vmin=0.0, vmax=vmax,
                         shading="flat")
    disk = Circle((0, 0), 0.5, transform=ax.transData, facecolor="none")
    ax.add_patch(disk)
    mesh.set_clip_path(disk)
    ax.add_patch(Circle((0, 0), 0.5, facecolor="none", edgecolor="k", lw=1.2))
    ax.add_patch(Wedge((0, 0), 0.53, 135, 225, width=0.03, facecolor="0.2", edgecolor="none"))
    ax.text(-0.58, 0, "inner\nwall", ha="right", va="center", fontsize=9)
    ax.text(0.58, 0, "outer\nwall", ha="left", va="center", fontsize=9)
    cb = fig.colorbar(mesh, ax=ax, shrink=0.9, pad=0.02)
    cb.set_label("particle mass flux per cell [%]")
    ax.set_aspect("equal")
    ax.set_xlim(-0.78, 0.78)
    ax.set_ylim(-0.6, 0.6)
    ax.set_xlabel("radial / D  (inner wall -0.5, outer wall +0.5)")
    ax.set_ylabel(labels.binormal_name)
    where = f"{labels.station} = {station['station']:g}" if station else "probe"
    crossings = f", {station['crossings']} crossings" if station else ""
    window = f", {window_text([station])}" if station else ""
    ax.set_title(f"{title}: cross-section at {where}{crossings}\n(cf. Du et al. 2015, Fig. 8){window}",
                 fontsize=10)
    if station is not None and station["crossings"] == 0:
        ax.text(0, 0, "no crossings", ha="center", va="center", fontsize=11, color="w")
    save_figure(fig, png)


def save_figure(fig, png):
    """Writes png whole or not at all (a full disk leaves no empty or cut file)."""
    part = png + ".part"
    try:
        fig.savefig(part, dpi=DPI, format="png")
        os.replace(part, png)
    except BaseException:
        if os.path.exists(part):
            os.remove(part)
        raise
    finally:
        plt.close(fig)


def read_by_size(path):
    """probes_by_size.csv: probe name -> list of classes (diameter_mm, xi_lo, pct) in order."""
    probes = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            classes = probes.setdefault(row["probe"], {"station": _float(row["station_D"]),
                                                        "classes": {}})["classes"]
            c = classes.setdefault(int(row["size_class"]),
                                   {"diameter_mm": _float(row["diameter_mm"]), "xi": [], "pct": []})
            c["xi"].append(0.5 * (_float(row["xi_lo"]) + _float(row["xi_hi"])))
            c["pct"].append(_float(row["mass_percent_of_class"]))
    return probes


def plot_by_size(probes, title, png):
    """One panel per probe: each size class's mass profile from the inner to the outer wall."""
    names = list(probes)
    columns = min(len(names), 3)
    rows = (len(names) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.4 * rows), squeeze=False)
    for k, name in enumerate(names):
        ax = axes[k // columns][k % columns]
        classes = probes[name]["classes"]
        colours = plt.cm.viridis([i / max(1, len(classes) - 1) for i in range(len(classes))])
        for colour, (_, c) in zip(colours, sorted(classes.items())):
            ax.plot(c["xi"], c["pct"], "-o", ms=3, color=colour,
                    label=f"{c['diameter_mm']:.2f} mm")
        ax.set_title(f"{name}", fontsize=9)
        ax.set_xlabel("inner wall (0) -> outer wall (1)", fontsize=8)
        ax.set_ylabel("% of the class's mass", fontsize=8)
        ax.set_xlim(0, 1)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    for k in range(len(names), rows * columns):
        axes[k // columns][k % columns].axis("off")
    fig.suptitle(f"{title}: profiles by particle size", fontsize=10)
    fig.tight_layout()
    save_figure(fig, png)


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    directory, title = argv[1], argv[2]
    labels = Labels(title)
    csv_path = os.path.join(directory, "probes.csv")
    maps = sorted(glob.glob(os.path.join(directory, "probe_map_*.csv")))
    if not os.path.exists(csv_path) and not maps:
        print(f"plot_probes: neither {csv_path} nor probe_map_*.csv found", file=sys.stderr)
        return 1
    stations = read_stations(csv_path) if os.path.exists(csv_path) else []
    failures = 0

    def attempt(what, fn, *args):
        nonlocal failures
        try:
            fn(*args)
        except Exception as e:  # keep going: write what can be written
            failures += 1
            print(f"plot_probes: {what} failed: {e!r}", file=sys.stderr)

    if stations:
        attempt("distribution", plot_distribution, stations, labels, title,
                os.path.join(directory, "probes_distribution.png"))
        attempt("velocity", plot_velocity, stations, labels, title,
                os.path.join(directory, "probes_velocity.png"))
        if len(stations) >= 4:
            attempt("mean velocity", plot_mean_velocity, stations, labels, title,
                    os.path.join(directory, "probes_mean_velocity.png"))
    by_size_path = os.path.join(directory, "probes_by_size.csv")
    if os.path.exists(by_size_path):
        attempt("by size", plot_by_size, read_by_size(by_size_path), title,
                os.path.join(directory, "probes_by_size.png"))
    by_name = {s["name"]: s for s in stations}
    for path in maps:
        name = os.path.basename(path)[len("probe_map_"):-len(".csv")]
        grid = read_map(path)
        if not grid:
            print(f"plot_probes: {path} is empty", file=sys.stderr)
            continue
        attempt(f"map {name}", plot_map, grid, by_name.get(name), labels, title,
                os.path.join(directory, f"probe_map_{name}.png"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
