#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Compare two CFD-DEM models on one bend case's probes, next to the seed-to-seed noise.

usage: compare_models.py --case hv|vh|hh --run LABEL=DIR [--run LABEL=DIR ...]
                         [--seeds DIR_A DIR_B] --out OUTDIR

The first two --run's are compared (normally simplified and traditional); more runs are
plotted and listed only. --seeds: two runs of one model with different seeds, whose
difference is the noise the model difference is held against (Du et al. 2015, Figs. 6-9).

Inputs, per run folder (written by the engine; see scripts/plot_probes.py):
  probes.csv          required; per probe and bin: probe,station_D,bin,xi_lo,xi_hi,
                      mass_percent,mean_speed_m_s,... (blank speed: empty bin)
  summary.json        required; wall_time, coupling.steady_state.{particles_in_pipe_mean,
                      outlet_over_inlet}, gas.pressure_drop_Pa, model (null if missing)
  probe_map_NAME.csv  (hh, optional) '#' line, then rows inner (0) -> outer (1) wall of
                      columns binormal -0.5 -> 0.5 D, mass percent per cell
Stations (s/D downstream of the bend exit) per case:
  hv: distribution at 3 and 5, velocity at 10
  vh: distribution at 1 and 3, velocity at 10 (xi runs bottom (0) -> top (1))
  hh: maps at 0, 7, 9; mass-weighted mean speed against station 0..10

Outputs in OUTDIR (created), prefixed with the case (e.g. hv_):
  CASE_distribution.png   mass percent per bin at each distribution station (hv, vh)
  CASE_velocity.png       mean particle speed per bin at the velocity station (hv, vh)
  CASE_maps.png           cross-section maps, rows = runs, cols = stations (hh)
  CASE_mean_velocity.png  mean particle speed against station (hh)
  CASE_comparison.json    the metrics below and per-run summary numbers
  CASE_comparison.md      the same as a markdown table (also printed to stdout)

Metrics (models = first two runs, seeds = the --seeds pair):
  L1 distance of two distributions p, q (mass percent per bin or per map cell):
      sum_b |p_b - q_b| / 100, in [0, 2]: 0 = identical, 2 = no overlap at all.
  velocity: mean |speed_1 - speed_2| over bins non-empty in both runs [m/s].
  hh mean-speed curve: max over stations of |mean speed_1 - mean speed_2| [m/s].
Verdict (with --seeds): "within noise" if models <= 1.5 x seeds, else "beyond noise".

Exit status: 0 (also when a station has no crossings: the tables say so), 1 if a plot
failed, 2 on bad arguments or missing files. Use a Python with numpy and matplotlib
(Debian: /usr/bin/python3).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_probes import (DPI, Labels, mean_speed, plt, read_map, uniform_stairs,  # noqa: E402
                         read_stations, window_text)

CASES = {  # distribution stations, velocity stations, map stations, curve (hh)
    "hv": {"dist": [3.0, 5.0], "vel": [10.0], "maps": [], "curve": False},
    "vh": {"dist": [1.0, 3.0], "vel": [10.0], "maps": [], "curve": False},
    "hh": {"dist": [], "vel": [], "maps": [0.0, 7.0, 9.0], "curve": True},
}
NOISE_FACTOR = 1.5


class Fail(Exception):
    """Bad arguments or missing files: one line, exit 2."""


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise Fail(message)


def load_run(label, directory):
    csv_path = os.path.join(directory, "probes.csv")
    if not os.path.isfile(csv_path):
        raise Fail(f"{csv_path} not found")
    run = {"label": label, "dir": directory, "stations": read_stations(csv_path)}
    try:
        with open(os.path.join(directory, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        raise Fail(f"{label}: cannot read summary.json: {e}")

    def get(*keys):
        node = summary
        for k in keys:
            node = node.get(k) if isinstance(node, dict) else None
        return node

    run["summary"] = {
        "model": get("model") or get("coupling", "model") or get("gas", "model"),
        "wall_time": get("wall_time"),
        "particles_in_pipe_mean": get("coupling", "steady_state", "particles_in_pipe_mean"),
        "outlet_over_inlet": get("coupling", "steady_state", "outlet_over_inlet"),
        "pressure_drop_Pa": get("gas", "pressure_drop_Pa"),
    }
    return run


def station(run, s_d):
    """The probe at s/D == s_d with crossings, else None; 'why' says what was missing."""
    for s in run["stations"]:
        if abs(s["station"] - s_d) < 1e-6:
            return (s, None) if s["crossings"] > 0 else (None, f"no crossings in {run['label']}")
    return None, f"no probe at s/D = {s_d:g} in {run['label']}"


def station_map(run, s_d):
    s, why = station(run, s_d)
    if s is None:
        return None, why
    path = os.path.join(run["dir"], f"probe_map_{s['name']}.csv")
    if not os.path.isfile(path):
        return None, f"no probe_map_{s['name']}.csv in {run['label']}"
    grid = np.array(read_map(path), dtype=float)
    return (grid, None) if grid.size else (None, f"empty map in {run['label']}")


# --- metrics -------------------------------------------------------------------------

def l1(p, q):
    p, q = np.nan_to_num(np.ravel(p)), np.nan_to_num(np.ravel(q))
    if p.shape != q.shape:
        return None, f"bin counts differ ({p.size} vs {q.size})"
    return float(np.abs(p - q).sum() / 100.0), None


def speed_diff(s1, s2):
    a, b = np.array(s1["speed"], float), np.array(s2["speed"], float)
    if a.shape != b.shape:
        return None, "bin counts differ"
    both = ~np.isnan(a) & ~np.isnan(b)
    if not both.any():
        return None, "no bin non-empty in both"
    return float(np.abs(a[both] - b[both]).mean()), None


def curve(run):
    """{station: mass-weighted mean speed} over the stations with crossings."""
    pts = {s["station"]: mean_speed(s) for s in run["stations"] if s["crossings"] > 0}
    return {k: v for k, v in pts.items() if not math.isnan(v)}


def pair_metric(kind, s_d, pair):
    """(value, note) of one metric for a pair of runs."""
    if kind == "curve":
        c1, c2 = curve(pair[0]), curve(pair[1])
        common = set(c1) & set(c2)
        return ((max(abs(c1[k] - c2[k]) for k in common), None) if common
                else (None, "no station with data in both"))
    fetch = station_map if kind == "map" else station
    got = [fetch(r, s_d) for r in pair]
    notes = [why for _, why in got if why]
    if notes:
        return None, "; ".join(notes)
    a, b = got[0][0], got[1][0]
    return (l1(a, b) if kind == "map" else l1(a["pct"], b["pct"]) if kind == "dist"
            else speed_diff(a, b))


def metrics(case, models, seeds):
    spec = CASES[case]
    rows = [("dist", s, f"distribution L1, s/D = {s:g}", "") for s in spec["dist"]]
    rows += [("vel", s, f"velocity mean abs diff, s/D = {s:g}", "m/s") for s in spec["vel"]]
    rows += [("map", s, f"map L1, s/D = {s:g}", "") for s in spec["maps"]]
    if spec["curve"]:
        rows.append(("curve", None, "mean speed vs station, max abs diff", "m/s"))
    out = []
    for kind, s_d, name, unit in rows:
        m = {"metric": name, "kind": kind, "station_D": s_d, "unit": unit or None}
        m["models"], m["models_note"] = pair_metric(kind, s_d, models)
        if seeds:
            m["seeds"], m["seeds_note"] = pair_metric(kind, s_d, seeds)
            m["verdict"] = (None if m["models"] is None or m["seeds"] is None else
                            "within noise" if m["models"] <= NOISE_FACTOR * m["seeds"]
                            else "beyond noise")
        out.append(m)
    return out


# --- plots ---------------------------------------------------------------------------

def _styles(runs, seeds):
    """(run, plot kwargs): runs solid in tab10 colours, seeds thin and dashed."""
    out = [(r, dict(color=f"C{i}", lw=1.6, marker="o", ms=4, label=r["label"]))
           for i, r in enumerate(runs)]
    out += [(r, dict(color=("0.25", "0.6")[i % 2], lw=0.9, ls="--", marker=".", ms=3,
                     label=r["label"])) for i, r in enumerate(seeds)]
    return out


def across_label(case):
    if case == "vh":
        return "xi: bottom (0) -> top (1)  (the bend's outer wall is on top)"
    return "xi: inner wall (0) -> outer wall (1)"


def plot_profiles(case, stations, key, ylabel, what, runs, seeds, png):
    fig, axes = plt.subplots(1, len(stations), figsize=(5.2 * len(stations), 4.4),
                             layout="constrained", squeeze=False)
    used = []
    for ax, s_d in zip(axes[0], stations):
        empty, bins = [], 0
        for run, style in _styles(runs, seeds):
            s = station(run, s_d)[0]
            if s is None:
                empty.append(run["label"])
                continue
            used.append(s)
            bins = len(s["xi"])
            ax.plot(s["xi"], s[key], **style)
        if key == "pct" and bins:
            uniform_stairs(ax, bins, color="0.6")
        if empty:
            ax.text(0.99, 0.99, "no data: " + ", ".join(empty), transform=ax.transAxes,
                    ha="right", va="top", fontsize=8, color="0.4")
        ax.set(xlim=(0, 1), xlabel=across_label(case), ylabel=ylabel)
        ax.set_ylim(bottom=0)
        ax.set_title(f"s/D = {s_d:g}", fontsize=10)
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="best")
    st = ", ".join(f"{s:g}" for s in stations)
    fig.suptitle(f"{case}: {what} at s/D = {st} (cf. Du et al. 2015, Figs. 6-7)\n"
                 f"{window_text(used)}", fontsize=10)
    fig.savefig(png, dpi=DPI)
    plt.close(fig)


def plot_maps(case, stations, runs, png):
    labels = Labels(f"{case}_bend")  # "up" is up where the scene file is found
    grids = {(i, j): station_map(r, s)[0] for i, r in enumerate(runs)
             for j, s in enumerate(stations)}
    finite = [g[np.isfinite(g)] for g in grids.values() if g is not None]
    vmax = max((float(v.max()) for v in finite if v.size), default=1.0) or 1.0
    fig, axes = plt.subplots(len(runs), len(stations), squeeze=False, layout="constrained",
                             figsize=(3.2 * len(stations) + 1.0, 3.0 * len(runs)))
    image = None
    for (i, j), grid in grids.items():
        ax = axes[i][j]
        ax.set(aspect="equal", xlim=(-0.55, 0.55), ylim=(-0.55, 0.55), xticks=[], yticks=[])
        ax.add_patch(plt.Circle((0, 0), 0.5, fill=False, color="k", lw=1.0))
        if i == 0:
            ax.set_title(f"s/D = {stations[j]:g}", fontsize=10)
        if j == 0:
            ax.set_ylabel(f"{runs[i]['label']}\n{labels.binormal_name}", fontsize=8)
        if i == len(runs) - 1:
            ax.set_xlabel("inner wall (left) -> outer wall (right)", fontsize=8)
        if grid is None:
            ax.text(0, 0, station_map(runs[i], stations[j])[1], ha="center", va="center",
                    fontsize=7, wrap=True)
            continue
        data = grid.T  # rows: binormal, columns: radial (inner -> outer)
        if labels.binormal_sign < 0:
            data = data[::-1, :]
        image = ax.imshow(np.ma.masked_invalid(data), origin="lower", cmap="jet",
                          extent=(-0.5, 0.5, -0.5, 0.5), vmin=0.0, vmax=vmax,
                          interpolation="nearest")
        image.set_clip_path(plt.Circle((0, 0), 0.5, transform=ax.transData))  # pipe disk
    if image is not None:
        fig.colorbar(image, ax=axes, shrink=0.8).set_label("particle mass flux per cell [%]")
    used = [s for r in runs for s in r["stations"] if s["station"] in stations]
    fig.suptitle(f"{case}: cross-section maps (cf. Du et al. 2015, Fig. 8)\n"
                 f"{window_text(used)}", fontsize=10)
    fig.savefig(png, dpi=DPI)
    plt.close(fig)


def plot_curve(case, runs, seeds, png):
    fig, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    notes = []
    for run, style in _styles(runs, seeds):
        pts = sorted(curve(run).items())
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], **style)
        empty = [f"{s['station']:g}" for s in run["stations"] if s["crossings"] == 0]
        if empty and run in runs:
            notes.append(f"{run['label']}: no crossings at s/D = {', '.join(empty)}")
    if notes:
        ax.text(0.99, 0.01, "\n".join(notes), transform=ax.transAxes, ha="right",
                va="bottom", fontsize=7, color="0.4")
    ax.set_ylim(bottom=0)
    ax.set_xlabel("station s/D: pipe diameters downstream of the bend exit")
    ax.set_ylabel("mass-weighted mean particle speed [m/s]")
    ax.set_title(f"{case}: mean particle velocity along the outlet leg (cf. Fig. 9)\n"
                 f"{window_text([s for r in runs for s in r['stations']])}", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(png, dpi=DPI)
    plt.close(fig)


# --- report --------------------------------------------------------------------------

def _fmt(value, unit, note):
    if value is None:
        return f"n/a ({note})" if note else "n/a"
    return f"{value:.3f}" + (f" {unit}" if unit else "")


def markdown(case, runs, seeds, rows):
    a, b = runs[0]["label"], runs[1]["label"]
    head = ["metric", f"models ({a} vs {b})"] + (["seeds", "verdict"] if seeds else [])
    lines = [f"**{case}**: {a} vs {b}, {window_text([s for r in runs for s in r['stations']])}"
             + (f"; seeds: {seeds[0]['dir']} vs {seeds[1]['dir']}" if seeds else ""), "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m in rows:
        cells = [m["metric"], _fmt(m["models"], m["unit"], m["models_note"])]
        if seeds:
            cells += [_fmt(m["seeds"], m["unit"], m["seeds_note"]), m["verdict"] or "n/a"]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "| run | model | wall time [s] | particles in pipe | outlet/inlet "
              "| pressure drop [Pa] |", "|---|---|---|---|---|---|"]
    for r in runs + seeds:
        s = r["summary"]
        num = [(f"{s[k]:.{d}f}" if isinstance(s[k], (int, float)) else "n/a") for k, d in
               (("wall_time", 0), ("particles_in_pipe_mean", 0), ("outlet_over_inlet", 3),
                ("pressure_drop_Pa", 1))]
        lines.append(f"| {r['label']} | {s['model'] or 'n/a'} | " + " | ".join(num) + " |")
    return "\n".join(lines) + "\n"


def main(argv):
    p = Parser(prog="compare_models.py", add_help=True)
    p.add_argument("--case", required=True, choices=sorted(CASES))
    p.add_argument("--run", action="append", required=True, metavar="LABEL=DIR")
    p.add_argument("--seeds", nargs=2, metavar=("DIR_A", "DIR_B"))
    p.add_argument("--out", required=True)
    args = p.parse_args(argv[1:])
    if len(args.run) < 2:
        raise Fail("--run must be given at least twice (the two models compared)")
    runs = []
    for item in args.run:
        label, sep, directory = item.partition("=")
        if not sep or not label or not directory:
            raise Fail(f"--run expects LABEL=DIR, got {item!r}")
        if label in [r["label"] for r in runs]:
            raise Fail(f"--run label {label!r} given twice")
        runs.append(load_run(label, directory))
    seeds = [load_run(f"seed {i + 1} ({os.path.basename(os.path.normpath(d))})", d)
             for i, d in enumerate(args.seeds or [])]
    os.makedirs(args.out, exist_ok=True)
    case, spec = args.case, CASES[args.case]
    out = lambda name: os.path.join(args.out, f"{case}_{name}")  # noqa: E731
    failures = 0

    def attempt(what, fn, *fargs):
        nonlocal failures
        try:
            fn(*fargs)
        except Exception as e:  # keep going: write what can be written
            failures += 1
            print(f"compare_models: {what} plot failed: {e!r}", file=sys.stderr)

    if spec["dist"]:
        attempt("distribution", plot_profiles, case, spec["dist"], "pct",
                "particle mass flux per bin [%]", "particle distribution", runs, seeds,
                out("distribution.png"))
    if spec["vel"]:
        attempt("velocity", plot_profiles, case, spec["vel"], "speed",
                "mean particle speed [m/s]", "particle velocity", runs, seeds,
                out("velocity.png"))
    if spec["maps"]:
        attempt("maps", plot_maps, case, spec["maps"], runs, out("maps.png"))
    if spec["curve"]:
        attempt("mean velocity", plot_curve, case, runs, seeds, out("mean_velocity.png"))

    rows = metrics(case, runs[:2], seeds)
    report = {"case": case, "compared": [runs[0]["label"], runs[1]["label"]],
              "l1": "sum_b |p1_b - p2_b| / 100, in [0, 2]", "noise_factor": NOISE_FACTOR,
              "seeds": [s["dir"] for s in seeds] or None, "metrics": rows,
              "runs": {r["label"]: dict(dir=r["dir"], **r["summary"]) for r in runs + seeds}}
    with open(out("comparison.json"), "w") as f:
        json.dump(report, f, indent=2)
        f.write("\n")
    text = markdown(case, runs, seeds, rows)
    with open(out("comparison.md"), "w") as f:
        f.write(text)
    print(text, end="")
    return 1 if failures else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except Fail as e:
        print(f"compare_models: {e}", file=sys.stderr)
        sys.exit(2)
