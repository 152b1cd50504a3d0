# SPDX-License-Identifier: MIT
"""The harness's cases: what each runs and which figures it reads from a run folder.

DEM-only cases (wall impact, energy test, short dry H-V bend) give one figure each from
summary.json. The coupled H-V case (scenes/hv_bend.toml shortened) gives the figures of
Du et al. 2015, Figs. 6-7 from probes.csv (the cross-section distributions at y/D = 3 and
5, the mean particle speed at every probe) and the residence time and largest overlap from
summary.json.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scripts"))
from plot_probes import mean_speed, read_stations  # noqa: E402


class Case:
    """scene: relative to the repository; figures: name -> f(summary, run_dir); stations: the
    probe stations (s/D) whose cross-section distributions are compared (coupled cases)."""

    def __init__(self, name, scene, coupled, figures, title, stations=()):
        self.name, self.scene, self.coupled, self.figures, self.title = name, scene, coupled, figures, title
        self.stations = stations


def summary_figure(path):
    """A figure read from summary.json by a key path."""
    def read(s, _run_dir):
        for k in path:
            s = s[k]
        return float(s)
    return read


DEM_CASES = [
    Case("wall_impact", "scenes/wall_impact.toml", False,
         {"max_overlap_percent_of_diameter": summary_figure(["metrics", "max_overlap_percent_of_diameter"])},
         "wall impact, 1 m/s"),
    Case("energy_test", "scenes/energy_test.toml", False,
         {"energy_error_percent": summary_figure(["metrics", "energy_error_percent"])},
         "energy test, 7 m/s, e = 1"),
    Case("hv_bend_dry", "scenes/hv_bend_dry.toml", False,
         {"max_overlap_ratio": summary_figure(["stability", "max_overlap_ratio"])},
         "dry H-V bend (short)"),
]

COUPLED_FIGURES = {
    "max_overlap_ratio": summary_figure(["stability", "max_overlap_ratio"]),
    "residence_time_s": summary_figure(["particles", "residence_time", "mean"]),
}
# The coupled H-V bend: distributions at y/D = 3 and 5, speed at 3, 5 and 10 (Du et al. 2015,
# Figs. 6-7); shortened by the harness.
COUPLED = Case("hv_bend_coupled", "scenes/hv_bend.toml", True, COUPLED_FIGURES, "coupled H-V bend (short)",
               stations=(3.0, 5.0))
# --full: the three bend cases as the scenes stand (3 s). H-H has maps, not distributions.
FULL_CASES = [
    Case("hv_bend_full", "scenes/hv_bend.toml", True, COUPLED_FIGURES, "H-V bend, 3 s", stations=(3.0, 5.0)),
    Case("vh_bend_full", "scenes/vh_bend.toml", True, COUPLED_FIGURES, "V-H bend, 3 s", stations=(1.0, 3.0)),
    Case("hh_bend_full", "scenes/hh_bend.toml", True, COUPLED_FIGURES, "H-H bend, 3 s"),
]


def probe_figures(run_dir):
    """Per probe station: the distribution (mass percent per bin) and the mass-weighted mean speed."""
    path = os.path.join(run_dir, "probes.csv")
    if not os.path.exists(path):
        return {}
    return {s["station"]: {"pct": s["pct"], "speed": mean_speed(s), "crossings": s["crossings"]}
            for s in read_stations(path)}


def l1(p, q):
    """L1 distance of two distributions in mass percent per bin: sum |p - q| / 100, in [0, 2]."""
    if len(p) != len(q) or any(math.isnan(x) for x in list(p) + list(q)) or not sum(p) or not sum(q):
        return math.nan
    return sum(abs(a - b) for a, b in zip(p, q)) / 100.0


def coupled_time_step(dt_wanted, gas_dt):
    """(DEM step, coupling.refresh_steps) for a coupled run wanting dt_wanted: the largest step
    <= dt_wanted that splits gas.dt into a whole number n of sub-steps (a scene rule) with a
    refresh interval of 20-25 sub-steps dividing n (the scenes use 25 at 5e-6 s). The gas
    state is then refreshed every ~25 DEM steps in every configuration, so that its cost per
    DEM step, and the DEM speedup, do not depend on the stiffness; n <= 25: once per gas step."""
    n = max(1, math.ceil(gas_dt / dt_wanted - 1e-9))
    while True:
        if n <= 25:
            return gas_dt / n, n
        for d in range(25, 19, -1):
            if n % d == 0:
                return gas_dt / n, d
        n += 1


def read_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)
