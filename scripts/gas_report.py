#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Pressure drop of gas-only bend runs beside a Blasius + bend-loss estimate.

usage: gas_report.py OUT_DIR... (each holding the summary.json of a *_bend_gas run)

Estimate between the two pressure stations (one diameter inside each end, a centreline
distance L apart): dp = f L/D q + K q + rho g dz, with Blasius f = 0.316 Re^-0.25,
q = rho U^2 / 2, K = 0.21-0.30 for a 90 degree bend with R/D = 1 at Re ~ 5e4 (Ito 1960;
Idelchik), and the hydrostatic rise dz of the outlet station above the inlet one.
"""
import json
import sys
import tomllib


def main():
    print(f"{'run':<16}{'U [m/s]':>8}{'Re':>8}{'f':>8}{'L [m]':>7}{'dz [m]':>7}"
          f"{'computed [Pa]':>15}{'estimate [Pa]':>17}")
    for d in sys.argv[1:]:
        s = json.load(open(f"{d}/summary.json"))
        with open(s["scene_file"], "rb") as f:
            scene = tomllib.load(f)
        gas = scene["gas"]
        rho, mu, u = gas.get("density", 1.225), gas.get("viscosity", 1.8e-5), gas["inlet_velocity"]
        dia = scene["geometry"]["diameter"]
        axis = scene["geometry"]["inlet_axis"]
        re = rho * u * dia / mu
        fr = 0.316 * re ** -0.25
        q = 0.5 * rho * u * u
        length = s["gas"]["pressure_drop_stations_m"]
        # Rise of the downstream station above the upstream one: outlet leg vertical (H-V):
        # bend rise R + outlet leg - D; inlet leg vertical (V-H): inlet leg - D + R.
        seg = scene["geometry"]["segment"]
        turn = seg[1]["turn"]
        r_bend = seg[1]["bend_radius"]
        dz = 0.0
        if turn[2] != 0:  # outlet leg vertical
            dz = r_bend + seg[2]["length"] - dia
        elif axis[2] != 0:  # inlet leg vertical
            dz = seg[0]["length"] - dia + r_bend
        hydro = rho * 9.81 * dz
        lo = fr * length / dia * q + 0.21 * q + hydro
        hi = fr * length / dia * q + 0.30 * q + hydro
        print(f"{s['scene']:<16}{u:>8.1f}{re:>8.0f}{fr:>8.4f}{length:>7.3f}{dz:>7.2f}"
              f"{s['gas']['pressure_drop_Pa']:>15.1f}{f'{lo:.0f} - {hi:.0f}':>17}")


if __name__ == "__main__":
    main()
