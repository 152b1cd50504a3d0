#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Pressure drop of gas runs in a pipe beside a Blasius + bend-loss estimate, and where
the loss is made (the loss breakdown of summary.json: per pipe section the pressure drop
against Blasius friction and rho g dz, and the section's momentum balance).

usage: gas_report.py OUT_DIR... [--markdown]   (each holding a gas run's summary.json)

Estimate between the pressure stations one diameter inside each end (a centreline
distance L apart): dp = f L/D q + K q + rho g dz, Blasius f = 0.316 Re^-0.25,
q = rho U^2 / 2, K for a 90 degree bend of R/D = 1 from Idelchik (Handbook of Hydraulic
Resistance, diagram 6-1: K = 0.21 x 11.5 Re^-0.19 for 4e4 < Re < 3e5), with the band
0.2-0.45 that the usual correlations span at these Re.
"""
import json
import math
import sys


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def table(head, rows, md):
    if md:
        out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        out += ["| " + " | ".join(r) + " |" for r in rows]
        return "\n".join(out)
    w = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
    out = ["  ".join(h.rjust(w[i]) for i, h in enumerate(head))]
    out += ["  ".join(c.rjust(w[i]) for i, c in enumerate(r)) for r in rows]
    return "\n".join(out)


def load(d):
    path = d.rstrip("/") + "/summary.json"
    try:
        with open(path) as f:
            s = json.load(f)
    except (OSError, ValueError) as e:
        raise SystemExit(f"gas_report: {path}: {e}")
    b = s.get("gas", {}).get("loss_breakdown")
    if not b:
        raise SystemExit(f"gas_report: {path}: no gas loss breakdown (not a gas run in a pipe)")
    return s, b


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    md = "--markdown" in sys.argv
    if not args:
        print(__doc__.strip())
        return 2
    runs = [load(d) for d in args]
    rows = []
    for s, b in runs:
        re_, q = b["reynolds"], b["dynamic_pressure_Pa"]
        k_ref = 0.21 * 11.5 * re_ ** -0.19
        base = b["station_friction_blasius_Pa"] + b["station_hydrostatic_Pa"]
        rows.append([s["scene"], f"{b['bulk_velocity_m_s']:.1f}", f"{re_:.0f}", f"{b['station_length_m']:.3f}",
                     f"{b['station_friction_blasius_Pa']:.1f}", f"{b['station_hydrostatic_Pa']:.1f}",
                     f"{s['gas']['pressure_drop_Pa']:.1f}", f"{base + k_ref * q:.0f} ({base + 0.2 * q:.0f}-{base + 0.45 * q:.0f})",
                     f"{b['bend_loss_coefficient']:.3f}", f"{k_ref:.3f}"])
    print(table(["run", "U m/s", "Re", "L m", "Blasius Pa", "rho g dz Pa", "computed Pa",
                 "estimate Pa (K 0.2-0.45)", "K", "K Idelchik"], rows, md))
    for s, b in runs:
        q = b["dynamic_pressure_Pa"]
        print(f"\n{s['scene']}: loss breakdown (q = {q:.4g} Pa, Blasius {b['blasius_gradient_Pa_m']:.4g} Pa/m)")
        rows = []
        for sec in b["sections"]:
            rows.append([sec["name"], f"{sec['s_end_m'] - sec['s_begin_m']:.3f}", f"{sec['pressure_drop_Pa']:.1f}",
                         f"{sec['friction_blasius_Pa']:.1f}", f"{sec['hydrostatic_Pa']:.1f}",
                         f"{sec['excess_loss_Pa']:.1f}", f"{sec['excess_loss_Pa'] / q:.3f}",
                         f"{norm(sec['wall_shear_force_N']):.4f}", f"{norm(sec['wall_pressure_force_N']):.4f}",
                         f"{norm(sec['momentum_flux_change_N']):.4f}", f"{norm(sec['residual_N']):.4f}"])
        print(table(["section", "length m", "dp Pa", "Blasius Pa", "rho g dz Pa", "excess Pa", "excess/q",
                     "|shear| N", "|wall p| N", "|momentum| N", "|residual| N"], rows, md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
