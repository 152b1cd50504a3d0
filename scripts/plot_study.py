#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Plots of Elbow's Section 3 studies, shaped like Du et al. 2015 Figs. 1 and 3.

usage: plot_study.py overlap|timestep STUDY.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def plot_overlap(rows, png):
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    speeds = sorted({float(r["impact_speed_m_s"]) for r in rows})
    for v in speeds:
        sel = [r for r in rows if float(r["impact_speed_m_s"]) == v]
        sel.sort(key=lambda r: float(r["shear_modulus_Pa"]))
        ok = [r for r in sel if r["passed_through"] == "0"]
        line, = ax.plot([float(r["shear_modulus_Pa"]) for r in ok],
                        [float(r["max_overlap_percent_diameter"]) for r in ok],
                        "o-", label=f"{v:g} m/s")
        through = [r for r in sel if r["passed_through"] == "1"]
        if through:
            g_limit = max(float(r["shear_modulus_Pa"]) for r in through)
            ax.axvline(g_limit, color=line.get_color(), ls=":", lw=1)
            ax.annotate(f"passes through\nat G <= {g_limit:.0e}", (g_limit, 45),
                        color=line.get_color(), fontsize=7, rotation=90, va="top", ha="right")
    ax.set_xscale("log")
    ax.set_xlabel("shear modulus G [Pa]")
    ax.set_ylabel("max normal overlap / diameter [%]")
    ax.set_ylim(0, 50)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(title="impact speed")
    ax.set_title("Overlap against stiffness (cf. Du et al. 2015, Fig. 1)")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def shown_fractions(sel, tolerance=0.05, most=6):
    """At most `most` fractions C: the smallest and largest, the last accepted and the first
    rejected (error above the tolerance), the rest spread evenly. Twelve overlapping curves
    per panel could not be told apart; every fraction stays in the CSV."""
    fractions = sorted({float(r["C"]) for r in sel})
    if len(fractions) <= most:
        return fractions, fractions
    worst = {c: max(float(r["error_percent"]) for r in sel if float(r["C"]) == c) for c in fractions}
    keep = {fractions[0], fractions[-1]}
    ok = [c for c in fractions if worst[c] < tolerance]
    bad = [c for c in fractions if worst[c] >= tolerance]
    if ok:
        keep.add(max(ok))
    if bad:
        keep.add(min(bad))
    rest = [c for c in fractions if c not in keep]
    while len(keep) < most and rest:
        step = len(rest) / (most - len(keep) + 1)
        pick = rest[min(len(rest) - 1, int(step))]
        keep.add(pick)
        rest.remove(pick)
    return sorted(keep), fractions


def plot_timestep(rows, png):
    moduli = sorted({float(r["shear_modulus_Pa"]) for r in rows}, reverse=True)
    fig, axes = plt.subplots(1, len(moduli), figsize=(5.2 * len(moduli), 4.2), squeeze=False)
    for ax, g in zip(axes[0], moduli):
        sel = [r for r in rows if float(r["shear_modulus_Pa"]) == g]
        fractions, every = shown_fractions(sel)
        colours = plt.cm.viridis([i / max(1, len(fractions) - 1) for i in range(len(fractions))])
        for c, colour in zip(fractions, colours):
            pts = [r for r in sel if float(r["C"]) == c]
            x = [int(r["collision"]) for r in pts]
            # The running maximum: what the acceptance (max error < 0.05 %) is judged on; the
            # raw error swings from one collision to the next and hides the other curves.
            y, worst = [], 0.0
            for r in pts:
                worst = max(worst, float(r["error_percent"]))
                y.append(worst)
            ax.plot(x, y, lw=0.9, color=colour, label=f"C = {c:g}")
            if x:  # label at the line's end, so a curve is named where it is
                ax.annotate(f"{c:g}", (x[-1], max(y[-1], 1e-12)), fontsize=7, color=colour,
                            xytext=(3, 0), textcoords="offset points", va="center")
        ax.axhline(0.05, color="k", ls="--", lw=0.8, label="0.05 % limit")
        ax.set_yscale("log")
        ax.set_xlabel("collision count")
        ax.set_ylabel("max energy error so far, |v - v0| / v0 [%]")
        shown = "" if len(fractions) == len(every) else f" ({len(fractions)} of {len(every)} C shown)"
        ax.set_title(f"G = {g:.0e} Pa{shown}")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    fig.suptitle("Energy-conservation test (cf. Du et al. 2015, Fig. 3); all C in timestep.csv")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    kind, path, png = sys.argv[1:4]
    rows = read(path)
    {"overlap": plot_overlap, "timestep": plot_timestep}[kind](rows, png)


if __name__ == "__main__":
    main()
