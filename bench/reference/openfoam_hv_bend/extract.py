#!/usr/bin/env python3
"""Collect the sampled profiles and cross-section pressures of a finished case.

Usage: python3 extract.py CASE_DIR OUT_DIR
Writes OUT_DIR/profiles.csv, OUT_DIR/pressure.csv and prints the pressure summary.
p of simpleFoam is kinematic (p/rho); pressure.csv gives p*rho in Pa.
"""
import glob, math, os, sys

RHO, U0, D = 1.225, 11.9, 0.05
Q = 0.5 * RHO * U0 ** 2
XI, XO, YW = 0.525, 0.575, 0.025

def latest(dirpath):
    ts = [d for d in os.listdir(dirpath) if d.replace('.', '', 1).isdigit()]
    return max(ts, key=float)

def read_csv(path):
    with open(path) as fh:
        hdr = fh.readline().strip().lstrip('#').split(',')
        rows = [dict(zip(hdr, map(float, l.split(',')))) for l in fh if l.strip()]
    return rows

def write_profiles(pdir, outfile):
    t = latest(pdir)
    lines = ["station_D,line,coordinate_m,r_over_D,u_axial_m_s"]
    for st in (1, 3, 5, 10):
        for line in ('bend_plane', 'side'):
            f = glob.glob(os.path.join(pdir, t, '%s_%dD_U*.csv' % (line, st)))
            if not f:
                f = [g for g in glob.glob(os.path.join(pdir, t, '%s_%dD_*.csv' % (line, st)))]
            rows = read_csv(f[0])
            for r in rows:
                uz = r.get('U_2', r.get('Uz'))
                if line == 'bend_plane':
                    c = r['x'] - XI
                else:
                    c = r['y']
                rod = (r['x'] - XI) / D if line == 'bend_plane' else (r['y'] + YW) / D
                lines.append("%d,%s,%.6f,%.5f,%.5f" % (st, line, c, rod, uz))
    with open(outfile, 'w') as fh:
        fh.write("\n".join(lines) + "\n")

def write_secondary(pdir, outfile):
    """mean in-plane speed |(U_x, U_y)| over each cross-section past the bend, / U0"""
    t = latest(pdir)
    lines = ["station_D,points,mean_inplane_speed_m_s,mean_inplane_over_U"]
    for f in sorted(glob.glob(os.path.join(pdir, t, 'section_*D_U*.csv'))):
        st = os.path.basename(f).split('_')[1][:-1].replace('p', '.')
        rows = read_csv(f)
        speeds = [math.hypot(r.get('U_0', r.get('Ux')), r.get('U_1', r.get('Uy'))) for r in rows]
        m = sum(speeds) / len(speeds)
        lines.append("%s,%d,%.5f,%.5f" % (st, len(speeds), m, m / U0))
    lines[1:] = sorted(lines[1:], key=lambda l: float(l.split(',')[0]))
    with open(outfile, 'w') as fh:
        fh.write("\n".join(lines) + "\n")
    print("".join(l + "\n" for l in lines), end="")

def main():
    case, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    for fo, fname in (('profiles', 'profiles.csv'), ('profiles_cell', 'profiles_cell.csv')):
        pdir = os.path.join(case, 'postProcessing', fo)
        if os.path.isdir(pdir):
            write_profiles(pdir, os.path.join(out, fname))
    sdir = os.path.join(case, 'postProcessing', 'sections')
    if os.path.isdir(sdir):
        write_secondary(sdir, os.path.join(out, 'secondary.csv'))
    residuals(case, os.path.join(out, 'residuals.csv'))
    # pressures
    res = []
    for d in sorted(glob.glob(os.path.join(case, 'postProcessing', 'p[xz]_*'))):
        name = os.path.basename(d)
        tdir = sorted(os.listdir(d), key=float)
        vals = []
        for td in tdir:
            for fn in glob.glob(os.path.join(d, td, '*.dat')):
                for l in open(fn):
                    if l.startswith('#') or not l.strip():
                        continue
                    a = l.split()
                    vals.append((float(a[0]), float(a[1])))
        vals.sort()
        axis, num = name[1], name[3:].replace('m', '-').replace('p', '.')
        pos = float(num)
        # centreline distance from the inlet (x = -1.0)
        if axis == 'x':
            s = pos + 1.0
        else:
            s = 1.5 + math.pi / 2 * 0.05 + (pos - 0.05)
        res.append((s, axis, pos, vals[-1][1] * RHO, vals[-1][0],
                    vals[-2][1] * RHO if len(vals) > 1 else float('nan')))
    res.sort()
    with open(os.path.join(out, 'pressure.csv'), 'w') as fh:
        fh.write("station,axis,position_m,s_centreline_from_inlet_m,p_area_mean_Pa,iteration,p_prev_write_Pa\n")
        for s, axis, pos, p, it, pprev in res:
            fh.write("%s=%g,%s,%g,%.5f,%.4f,%d,%.4f\n" % (axis, pos, axis, pos, s, p, it, pprev))
    P = {(a, round(pos, 4)): (s, p) for s, a, pos, p, _, _ in res}
    def grad(a, b):
        (s1, p1), (s2, p2) = P[('x', a)], P[('x', b)]
        return (p1 - p2) / (s2 - s1)
    print("q = %.4f Pa" % Q)
    for a, b in ((-0.5, -0.3), (-0.3, -0.1), (-0.1, 0.05), (0.05, 0.2), (0.2, 0.35), (-0.3, 0.35), (-0.1, 0.35)):
        print("gradient x=%g..%g: %.4f Pa/m" % (a, b, grad(a, b)))
    for a, b in ((0.5, 0.7), (0.7, 0.9), (0.9, 1.0)):
        (s1, p1), (s2, p2) = P[('z', a)], P[('z', b)]
        print("gradient z=%g..%g: %.4f Pa/m" % (a, b, (p1 - p2) / (s2 - s1)))
    s1, p1 = P[('x', 0.05)]
    s2, p2 = P[('z', 1.0)]
    dp = p1 - p2
    L = s2 - s1
    for a, b in ((-0.1, 0.35), (0.05, 0.35)):
        G = grad(a, b)
        f = G * D / Q
        K = (dp - G * L) / Q
        print("dp(x=0.05 -> z=1.0) = %.4f Pa over L = %.4f m; G(x=%g..%g) = %.4f Pa/m, f = %.5f, K = %.4f"
              % (dp, L, a, b, G, f, K))
    print("p(x=0.4999) - p(z=0.0501) = %.4f Pa" % (P[('x', 0.4999)][1] - P[('z', 0.0501)][1]))



def residuals(case, outfile, every=10):
    """initial residuals (every `every` iterations) from the solverInfo function object"""
    fn = sorted(glob.glob(os.path.join(case, 'postProcessing', 'residuals', '*', 'solverInfo.dat')))[0]
    hdr = None
    rows = []
    for l in open(fn):
        if l.startswith('# Time'):
            hdr = l[1:].split()
            continue
        if l.startswith('#') or not l.strip():
            continue
        a = l.split()
        d = dict(zip(hdr, a))
        it = int(float(d['Time']))
        if it == 1 or it % every == 0:
            rows.append("%d,%s,%s,%s,%s,%s,%s" % (it, d['Ux_initial'], d['Uy_initial'], d['Uz_initial'],
                                                   d['p_initial'], d['k_initial'], d['epsilon_initial']))
    with open(outfile, 'w') as fh:
        fh.write("iteration,Ux,Uy,Uz,p,k,epsilon\n" + "\n".join(rows) + "\n")


if __name__ == '__main__':
    main()
