#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The state diagram of an `elbow sweep` (docs/outputs.md, "Sweeps").

usage: plot_sweep.py DIR TITLE

Reads DIR/sweep.json (written by engine/app/sweep.cpp) and writes DIR/sweep.png: the pressure
drop per metre of each completed case against the first varied key, one line per
combination of the other keys, each line's minimum circled (the velocity of minimum pressure
drop when the first key is gas.inlet_velocity: the Zenz diagram at a fixed solids rate), and
the cases whose run found a conveying limit (flow_regime saltation, choking, blockage or not
steady) marked in red.
Run it with a Python that has matplotlib (Debian: /usr/bin/python3 with python3-matplotlib).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out, title = sys.argv[1], os.path.basename(sys.argv[2])
    with open(os.path.join(out, "sweep.json")) as f:
        sweep = json.load(f)
    axes = sweep["axes"]
    first = axes[0]["key"]
    lines = {}
    for row in sweep["cases"]:
        if row["status"] != "completed" or row["pressure_gradient_Pa_m"] is None:
            continue
        others = ", ".join(f"{a['key']} = {row['values'][a['key']]}" for a in axes[1:])
        lines.setdefault(others, []).append((float(row["values"][first]),
                                             row["pressure_gradient_Pa_m"],
                                             row.get("flow_regime") or "dilute"))
    if not lines:
        sys.exit("plot_sweep.py: no completed case with a pressure drop")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    marks = {"saltation": "s", "choking": "^", "blockage": "X", "not steady": "d"}
    shown = set()
    for label, points in lines.items():
        points.sort()
        x, y, regime = zip(*points)
        line, = ax.plot(x, y, "o-", label=label or None)
        k = min(range(len(y)), key=lambda i: y[i])
        ax.plot(x[k], y[k], "o", ms=14, mfc="none", mec="k")
        for xi, yi, r in points:  # a conveying limit found in the run: marked, named once
            if r in marks:
                ax.plot(xi, yi, marks[r], ms=11, mfc="none", mec="r",
                        label=r if r not in shown else None)
                shown.add(r)
    ax.set_xlabel(first)
    ax.set_ylabel("pressure drop per metre [Pa/m]")
    ax.set_title(f"{title}: {len(sweep['cases'])} cases (minimum circled)")
    ax.grid(alpha=0.3)
    if len(lines) > 1 or shown:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep.png"), dpi=110)


if __name__ == "__main__":
    main()
