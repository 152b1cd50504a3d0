#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The coupled bend cases over several seeds per model, and two sets of runs side by side.

usage: seed_study.py --set LABEL=DIR [--set LABEL=DIR ...] [--case hv|vh|hh ...] --out FILE.md

Each DIR holds run folders named CASE_MODEL_sSEED (e.g. hv_simplified_s2), as
`elbow run scenes/CASE_bend.toml --set gas.model=MODEL --set scene.seed=SEED --out ...`
writes them. Per case, model and set, over the seeds (mean, and min-max):
  particles in the pipe (steady mean), residence time (mean, s), pressure drop (Pa);
  the near-wall seen gas speed over the wall law (summary coupling.near_wall: share below
  0.4, share within 10 %, median; missing in runs that predate it);
  the share of particles within 5 mm of the wall 10 D past the bend (from the snapshots at
  t >= 1 s, particle centres in the slab 9.5-10.5 D; a uniform spread gives 28 %: the
  annulus 5 mm deep of the disc the centres of 1.4 mm particles can reach), and the mean
  axial particle speed there of those within 5 mm and of the others;
And the models against the noise: the mean L1 distance between the distributions of two
runs (sum |p - q| / 100) over the pairs of seeds within a model ("seeds") and over the pairs
across the models ("models"); H-H also the mean-speed curve (max over stations of the
difference of the seed-averaged curves, against the same for seeds within a model) and the
station of its minimum. A model difference counts as resolved when "models" exceeds "seeds"
by more than 1.5x (as scripts/compare_models.py). Use a Python with numpy and h5py (Debian:
/usr/bin/python3).
"""
import argparse
import glob
import itertools
import json
import math
import os
import re
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_probes import mean_speed, read_stations  # noqa: E402

D, R, PARTICLE_R = 0.05, 0.025, 0.0014
# bend exit and outlet axis of the shipped scenes (inlet at the origin, 0.5 m leg, R/D = 1)
OUTLET = {"hv": ((0.55, 0.0, 0.05), (0.0, 0.0, 1.0)),
          "vh": ((0.05, 0.0, 0.55), (1.0, 0.0, 0.0)),
          "hh": ((0.55, 0.05, 0.0), (0.0, 1.0, 0.0))}
DIST = {"hv": [3.0, 5.0], "vh": [1.0, 3.0], "hh": [0.0, 7.0, 9.0]}
UNIFORM_5MM = ((R - PARTICLE_R) ** 2 - (R - 0.005) ** 2) / (R - PARTICLE_R) ** 2


def runs_in(directory):
    out = {}
    for path in sorted(glob.glob(os.path.join(directory, "*_s*"))):
        m = re.fullmatch(r"(hv|vh|hh)_(simplified|traditional)_s(\d+)", os.path.basename(path))
        if m and os.path.isfile(os.path.join(path, "summary.json")):
            out.setdefault((m.group(1), m.group(2)), []).append(path)
    return out


def wall_share(run, case, station=10.0, t_start=1.0):
    """In the slab station +- 0.5 D, snapshots from t_start: the share of particle centres
    within 5 mm of the wall, the mean axial particle speed of those and of the others."""
    exit_point, axis = (np.array(v) for v in OUTLET[case])
    near = total = 0
    speed_near, speed_core = [], []
    with h5py.File(os.path.join(run, "particles.h5"), "r") as f:
        for name in f["snapshots"]:
            g = f["snapshots"][name]
            if g.attrs["time"] < t_start - 1e-9:
                continue
            x = g["position"][:] - exit_point
            s = x @ axis
            radial = np.linalg.norm(x - np.outer(s, axis), axis=1)
            sel = np.abs(s - station * D) < 0.5 * D
            wall = sel & (R - radial < 0.005)
            total += int(sel.sum())
            near += int(wall.sum())
            axial = g["velocity"][:] @ axis
            speed_near += list(axial[wall])
            speed_core += list(axial[sel & ~wall])
    mean = lambda v: float(np.mean(v)) if v else math.nan  # noqa: E731
    return (near / total if total else math.nan), mean(speed_near), mean(speed_core)


def run_figures(run, case):
    with open(os.path.join(run, "summary.json")) as f:
        s = json.load(f)
    fig = {"particles": s["coupling"]["steady_state"].get("particles_in_pipe_mean", math.nan),
           "residence_s": (s["particles"].get("residence_time") or {}).get("mean", math.nan),
           "dp_Pa": s["gas"]["pressure_drop_Pa"]}
    fig["wall_share_10D"], fig["speed_wall_10D"], fig["speed_core_10D"] = wall_share(run, case)
    nw = s["coupling"].get("near_wall")
    fig["seen_below_0_4"] = nw["share_below_0_4"] if nw else math.nan
    fig["seen_within_10pct"] = nw["share_0_9_to_1_1"] if nw else math.nan
    fig["seen_median"] = nw["median_ratio"] if nw else math.nan
    stations = {st["station"]: st for st in read_stations(os.path.join(run, "probes.csv"))}
    fig["dist"] = {sd: np.array(stations[sd]["pct"]) for sd in DIST[case] if sd in stations}
    if case == "hh":
        fig["curve"] = {sd: mean_speed(st) for sd, st in sorted(stations.items())}
    return fig


def l1(p, q):
    return float(np.abs(np.nan_to_num(p) - np.nan_to_num(q)).sum() / 100.0)


def summarise(values):
    v = [x for x in values if not (isinstance(x, float) and math.isnan(x))]
    if not v:
        return "–"
    mean = sum(v) / len(v)
    digits = 3 if abs(mean) < 10 else 1 if abs(mean) < 1000 else 0
    return f"{mean:.{digits}f} ({min(v):.{digits}f}–{max(v):.{digits}f})"


def noise_rows(case, sets):
    rows = []
    for label, runs in sets.items():
        a = runs.get((case, "simplified"), [])
        b = runs.get((case, "traditional"), [])
        if not a or not b:
            continue
        for sd in DIST[case]:
            within = [l1(x["dist"][sd], y["dist"][sd]) for group in (a, b)
                      for x, y in itertools.combinations(group, 2)
                      if sd in x["dist"] and sd in y["dist"]]
            across = [l1(x["dist"][sd], y["dist"][sd]) for x in a for y in b
                      if sd in x["dist"] and sd in y["dist"]]
            if within and across:
                w, c = np.mean(within), np.mean(across)
                rows.append((label, f"distribution L1, s/D = {sd:g}", f"{c:.3f}", f"{w:.3f}",
                             "resolved" if c > 1.5 * w else "within noise"))
        if case == "hh":
            st = sorted(a[0]["curve"])

            def curve(g):
                return np.array([g["curve"].get(k, math.nan) for k in st])

            ca = np.nanmean([curve(g) for g in a], axis=0)
            cb = np.nanmean([curve(g) for g in b], axis=0)
            within = [float(np.nanmax(np.abs(curve(x) - curve(y))))
                      for group in (a, b) for x, y in itertools.combinations(group, 2)]
            diff = float(np.nanmax(np.abs(ca - cb)))
            w = float(np.mean(within)) if within else math.nan
            rows.append((label, "mean speed vs station, max abs diff (m/s)", f"{diff:.3f}",
                         f"{w:.3f}", "resolved" if diff > 1.5 * w else "within noise"))
            rows.append((label, "station of the speed minimum (x/D): simplified / traditional",
                         f"{st[int(np.nanargmin(ca))]:g} / {st[int(np.nanargmin(cb))]:g}", "", ""))
            mid = [i for i, k in enumerate(st) if 4 <= k <= 6]
            rows.append((label, "traditional minus simplified mean speed, x/D = 4-6 (m/s)",
                         f"{np.nanmean(cb[mid] - ca[mid]):+.3f}", "", ""))
    return rows


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--set", action="append", required=True, metavar="LABEL=DIR")
    p.add_argument("--case", action="append", choices=["hv", "vh", "hh"])
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    sets = {}
    for item in a.set:
        label, _, directory = item.partition("=")
        if not os.path.isdir(directory):
            print(f"seed_study.py: --set {item}: no such folder", file=sys.stderr)
            return 2
        sets[label] = {k: [run_figures(r, k[0]) for r in v] for k, v in runs_in(directory).items()}
    cases = a.case or ["hv", "vh", "hh"]
    keys = [("particles", "particles in pipe"), ("residence_s", "residence time [s]"),
            ("dp_Pa", "Δp [Pa]"),
            ("wall_share_10D", f"within 5 mm of the wall at 10 D (uniform {UNIFORM_5MM:.2f})"),
            ("speed_wall_10D", "axial speed there, within 5 mm [m/s]"),
            ("speed_core_10D", "axial speed there, the others [m/s]"),
            ("seen_below_0_4", "near wall: seen < 0.4 of the law"),
            ("seen_within_10pct", "near wall: seen within 10 %"),
            ("seen_median", "near wall: median seen / law")]
    lines = ["<!-- written by scripts/seed_study.py -->", ""]
    for case in cases:
        lines += [f"### {case.upper()}", "",
                  "| model | set | seeds | " + " | ".join(k[1] for k in keys) + " |",
                  "|---|---|---|" + "---|" * len(keys)]
        for model in ("simplified", "traditional"):
            for label, runs in sets.items():
                group = runs.get((case, model), [])
                if not group:
                    continue
                cells = [summarise([g[k] for g in group]) for k, _ in keys]
                lines.append(f"| {model} | {label} | {len(group)} | " + " | ".join(cells) + " |")
        rows = noise_rows(case, sets)
        if rows:
            lines += ["", "| set | metric | models | seeds | verdict |", "|---|---|---|---|---|"]
            lines += ["| " + " | ".join(r) + " |" for r in rows]
        lines.append("")
    text = "\n".join(lines)
    with open(a.out, "w") as f:
        f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
