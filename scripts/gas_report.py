#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Prints the gas loss breakdown of a run: per pipe section the pressure drop against
Blasius friction and the hydrostatic head, and the section's momentum balance (end and
wall pressure, wall shear, weight, momentum-flux change and the residual), then the bend
loss coefficient K beyond straight-pipe friction.

    scripts/gas_report.py OUT_DIR [--markdown]
"""
import json
import math
import sys


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def main():
    if len(sys.argv) < 2:
        print(__doc__.strip())
        return 2
    path = sys.argv[1].rstrip("/") + "/summary.json"
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        print(f"gas_report: {path}: {e}", file=sys.stderr)
        return 2
    gas = summary.get("gas", {})
    b = gas.get("loss_breakdown")
    if not b:
        print(f"gas_report: {path}: no gas loss breakdown (not a gas run in a pipe)", file=sys.stderr)
        return 2
    md = "--markdown" in sys.argv
    q = b["dynamic_pressure_Pa"]
    print(f"{summary.get('scene', '?')}: U_b = {b['bulk_velocity_m_s']:.3g} m/s, Re = {b['reynolds']:.3g}, "
          f"q = {q:.4g} Pa, Blasius {b['blasius_gradient_Pa_m']:.4g} Pa/m")
    head = ["section", "length m", "dp Pa", "Blasius Pa", "rho g dz Pa", "excess Pa", "excess/q",
            "shear N", "|wall p| N", "|momentum| N", "|residual| N"]
    rows = []
    for s in b["sections"]:
        rows.append([s["name"], f"{s['s_end_m'] - s['s_begin_m']:.3f}", f"{s['pressure_drop_Pa']:.1f}",
                     f"{s['friction_blasius_Pa']:.1f}", f"{s['hydrostatic_Pa']:.1f}",
                     f"{s['excess_loss_Pa']:.1f}", f"{s['excess_loss_Pa'] / q:.3f}",
                     f"{norm(s['wall_shear_force_N']):.4f}", f"{norm(s['wall_pressure_force_N']):.4f}",
                     f"{norm(s['momentum_flux_change_N']):.4f}", f"{norm(s['residual_N']):.4f}"])
    if md:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in rows:
            print("| " + " | ".join(r) + " |")
    else:
        w = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
        print("  ".join(h.rjust(w[i]) for i, h in enumerate(head)))
        for r in rows:
            print("  ".join(c.rjust(w[i]) for i, c in enumerate(r)))
    print(f"whole pipe (inlet to outlet face): {b['total_drop_Pa']:.1f} Pa; stations 1 D inside the ends: "
          f"{b['station_drop_Pa']:.1f} Pa over {b['station_length_m']:.3f} m; "
          f"bend loss coefficient K = {b['bend_loss_coefficient']:.3f} (beyond Blasius friction and rho g dz)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
