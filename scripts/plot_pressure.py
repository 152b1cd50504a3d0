#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The pressure along the pipe and where it is lost (docs/outputs.md, "Pressure breakdown").

usage: plot_pressure.py DIR TITLE

Reads what engine/io/pressure_output.cpp writes into DIR:
  pressure_along_pipe.csv  s_m,pressure_Pa: the final gas pressure's cross-section mean
                           against the distance along the centreline from the inlet face;
  pressure_sections.csv    per piece: its arc-length range, pressure drop, the gas's own part
                           (wall friction, momentum, hydrostatic), the solids' part (weight
                           support, acceleration and wall friction) and the rest.
It writes DIR/pressure_along_pipe.png: above, the pressure along the pipe with the bends
shaded; below, each piece's pressure drop as stacked bars, the gas's parts beside the
solids'.

Run it with a Python that has matplotlib (Debian: /usr/bin/python3 with python3-matplotlib).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(row, key):
    value = row.get(key, "")
    return float(value) if value not in ("", None) else None


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out, title = sys.argv[1], sys.argv[2]
    profile = read_rows(os.path.join(out, "pressure_along_pipe.csv"))
    s = [float(r["s_m"]) for r in profile]
    p = [float(r["pressure_Pa"]) for r in profile]
    sections_path = os.path.join(out, "pressure_sections.csv")
    pieces = read_rows(sections_path) if os.path.exists(sections_path) else []
    solids = any(number(r, "solids_Pa") is not None for r in pieces)

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 7.5),
                                      gridspec_kw={"height_ratios": [1, 1.1]})
    for r in pieces:
        if r["piece"].startswith("bend"):
            top.axvspan(float(r["s_begin_m"]), float(r["s_end_m"]), color="0.88", lw=0)
            top.text(0.5 * (float(r["s_begin_m"]) + float(r["s_end_m"])), 0.97, r["piece"],
                     transform=top.get_xaxis_transform(), ha="center", va="top", fontsize=8)
    top.plot(s, p, "-", color="C0", lw=1.5)
    top.set_xlabel("distance along the centreline s [m]  (inlet face 0)")
    top.set_ylabel("p [Pa]  (cross-section mean; outlet 0)")
    top.set_title(f"{title}: gas pressure along the pipe (final field)")
    top.grid(True, alpha=0.3)

    if pieces:
        names = [r["piece"] for r in pieces]
        x = list(range(len(pieces)))
        parts = [("gas_wall_friction_Pa", "gas: wall friction", "C0"),
                 ("gas_momentum_Pa", "gas: momentum", "C9"),
                 ("gas_hydrostatic_Pa", "gas: hydrostatic", "C2"),
                 ("rest_Pa", "rest (a bend's form loss)", "0.6")]
        if solids:
            parts += [("weight_support_Pa", "solids: weight support", "C3"),
                      ("acceleration_and_wall_friction_Pa", "solids: acceleration, friction",
                       "C1"),
                      ("bend_solids", "solids: in a bend", "C5")]
        up = [0.0] * len(pieces)
        down = [0.0] * len(pieces)
        for key, label, colour in parts:
            values = []
            for r in pieces:
                if key == "bend_solids":  # a bend's solids part is not split: shown whole
                    v = number(r, "solids_Pa") if number(r, "weight_support_Pa") is None else 0.0
                else:
                    v = number(r, key)
                values.append(v or 0.0)
            bases = [up[i] if v >= 0 else down[i] for i, v in enumerate(values)]
            bottom.bar(x, values, 0.6, bottom=bases, color=colour, label=label)
            for i, v in enumerate(values):
                if v >= 0:
                    up[i] += v
                else:
                    down[i] += v
        for i, r in enumerate(pieces):
            total = number(r, "pressure_drop_Pa")
            bottom.plot([i - 0.35, i + 0.35], [total, total], "k-", lw=1.5,
                        label="pressure drop" if i == 0 else None)
        bottom.axhline(0.0, color="k", lw=0.6)
        bottom.set_xticks(x)
        bottom.set_xticklabels(names)
        bottom.set_ylabel("pressure drop [Pa]")
        bottom.set_title("where it is lost, per piece" + (": gas beside solids" if solids else ""))
        bottom.grid(True, axis="y", alpha=0.3)
        bottom.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pressure_along_pipe.png"), dpi=130)


if __name__ == "__main__":
    main()
