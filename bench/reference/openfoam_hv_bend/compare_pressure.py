#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Cross-section mean static pressure along the H-V pipe, Elbow gas runs against the reference
(fine/pressure.csv), both relative to x = 0.05 m. Elbow's hydrostatic part rho g z is removed
(the reference has no gravity); its section mean is the volume-fraction-weighted mean of the
cells whose centre lies within h/2 of the plane.

usage: /usr/bin/python3 compare_pressure.py ELBOW_DIR [ELBOW_DIR ...]
"""
import csv
import glob
import os
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ref = {}
for r in csv.DictReader(open(os.path.join(HERE, 'fine', 'pressure.csv'))):
    ref[(r['axis'], float(r['position_m']))] = float(r['p_area_mean_Pa'])
for d in sys.argv[1:]:
    g = h5py.File(d + "/gas_grid.h5"); f = h5py.File(sorted(glob.glob(d + "/gas_0*.h5"))[-1])
    nodes, topo = g["nodes"][...], g["topology"][...]
    ctr = nodes[topo].mean(axis=1); vf = g["volume_fraction"][...]; p = f["pressure"][...]
    h = abs(nodes[topo[0, 6]] - nodes[topo[0, 0]])[0]
    p = p + 1.225 * 9.81 * ctr[:, 2]  # remove the hydrostatic part
    out = []
    keys = [('x', 0.05), ('x', 0.35), ('x', 0.4999), ('z', 0.0501), ('z', 0.1), ('z', 0.2), ('z', 0.3), ('z', 0.5), ('z', 0.7), ('z', 0.9), ('z', 1.0)]
    vals = {}
    for ax, pos in keys:
        if ax == 'x':
            sel = (np.abs(ctr[:, 0] - pos) < h / 2) & (ctr[:, 2] < 0.03)
        else:
            sel = (np.abs(ctr[:, 2] - pos) < h / 2) & (ctr[:, 0] > 0.52)
        vals[(ax, pos)] = np.sum(p[sel] * vf[sel]) / np.sum(vf[sel])
    e0 = vals[('x', 0.05)]; r0 = ref[('x', 0.05)]
    print(d)
    for k in keys:
        print("  %s=%-6g  elbow %7.1f   ref %7.1f" % (k[0], k[1], vals[k] - e0, ref[k] - r0))
