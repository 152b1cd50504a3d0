#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The sampling dictionary of the lines through the bend (fine/bend_lines/): radial lines in
the bend plane from the inner to the outer wall at bend angles 0, 30, 60, 90 degrees and across
the outlet leg 0.25 and 0.5 D past the exit, cell values of U, p, k, epsilon.

usage: python3 sample_bend.py > CASE/system/sampleBend
       postProcess -case CASE -dict system/sampleBend -latestTime -fields "(U p k epsilon)"
"""
import math
R, xc, zc = 0.05, 0.5, 0.05
lines = []
for th in (0, 30, 60, 90):
    t = math.radians(th)
    er = (math.sin(t), 0, -math.cos(t))
    a = (xc + (R - 0.025 + 1e-5) * er[0], 0, zc + (R - 0.025 + 1e-5) * er[2])
    b = (xc + (R + 0.025 - 1e-5) * er[0], 0, zc + (R + 0.025 - 1e-5) * er[2])
    lines.append("    bend_%d { type uniform; axis xyz; start (%.6g %.6g %.6g); end (%.6g %.6g %.6g); nPoints 41; }" % (th, *a, *b))
for zd in (0.25, 0.5):
    z = 0.05 + zd * 0.05
    lines.append("    post_%s { type uniform; axis xyz; start (0.52501 0 %.6g); end (0.57499 0 %.6g); nPoints 41; }" % (str(zd).replace('.', 'p'), z, z))
print("""FoamFile { version 2.0; format ascii; class dictionary; object sampleBend; }
functions { sampleBend {
type sets;
libs ("libsampling.so");
interpolationScheme cell;
setFormat csv;
fields (U p k epsilon);
sets
(
%s
);
} }
""" % "\n".join(lines))
