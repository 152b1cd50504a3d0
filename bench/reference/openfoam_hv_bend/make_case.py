#!/usr/bin/env python3
"""Generate the OpenFOAM (v1912) simpleFoam k-epsilon case of the Elbow H-V bend.

Geometry (m): D = 0.05, inlet leg along +x from x = -1.0 to x = 0.5 (y = z = 0),
90-degree bend of centreline radius R = 0.05 about (0.5, 0, 0.05) in the x-z plane,
outlet leg along +z from z = 0.05 to z = 1.05 at x = 0.55.
Body-fitted O-grid (central square + 4 outer blocks) swept along the centreline.

Usage: python3 make_case.py CASE_DIR [END_ITERATION] [--decomp] [--fine]
  writes system/, constant/, 0/; --decomp adds constant/cellDecomposition for 2 processors,
  --fine selects the finer mesh (10x10 square, 6 radial, 5 mm axial) instead of the base
  mesh (8x8 square, 5 radial, 6 mm axial).
"""
import math, os, sys

D = 0.05
RP = D / 2            # pipe radius
RB = 0.05             # bend centreline radius
XB = 0.5              # bend entry x
L_IN = 1.5            # inlet leg length (inlet at x = -1.0)
L_OUT = 1.0           # outlet leg length
U0 = 11.9
NU = 1.8e-5 / 1.225

FINE = "--fine" in sys.argv   # the finer mesh of the mesh check (92480 cells)

# cross-section resolution
A = 0.011             # half side of the central square
NC = 10 if FINE else 8               # cells along a side of the square / each 90-degree wall arc
NR = 6 if FINE else 5                # radial cells in each outer block
GR = 1.0              # radial grading (last/first, outward)

# longitudinal stations: (label, point on the centreline); blocks between them
def bend_point(th):   # th in radians, 0 = bend entry
    return (XB + RB * math.sin(th), 0.0, RB - RB * math.cos(th))

def frame(kind, th=0.0):
    """returns (centre, e1, e2) with e1 towards the inner side of the bend, e2 = -y,
    e1 x e2 = flow direction."""
    e2 = (0.0, -1.0, 0.0)
    if kind == 'in':
        return (0.0, 0.0, 1.0), e2
    if kind == 'bend':
        return (-math.sin(th), 0.0, math.cos(th)), e2
    return (-1.0, 0.0, 0.0), e2

X_FINE_IN = 0.35      # inlet leg fine (5 mm) from here to the bend
Z_FINE_OUT = 0.40     # outlet leg fine (5 mm) up to here
H = 0.005 if FINE else 0.006   # axial cell size near the bend

def n_graded(length, h_small, h_big):
    """cells and grading (big/small) of a geometric series from h_small to h_big."""
    ratio = h_big / h_small
    # geometric series: length = h_small*(q^n - 1)/(q - 1), q^(n-1) = ratio
    best = None
    for n in range(2, 2000):
        q = ratio ** (1.0 / (n - 1))
        L = h_small * (q ** n - 1) / (q - 1)
        if best is None or abs(L - length) < abs(best[1] - length):
            best = (n, L)
    return best[0], ratio

sections = []  # (centre, e1, e2)
def add_section(c, fr):
    sections.append((c, fr[0], fr[1]))

x_in = XB - L_IN
add_section((x_in, 0, 0), frame('in'))
add_section((X_FINE_IN, 0, 0), frame('in'))
add_section((XB, 0, 0), frame('in'))
add_section(bend_point(math.pi / 2), frame('out'))
add_section((XB + RB, 0, RB + Z_FINE_OUT - RB), frame('out'))
add_section((XB + RB, 0, RB + L_OUT), frame('out'))

n_in, g_in = n_graded(X_FINE_IN - x_in, H, 0.030 if FINE else 0.040)
n_fi = int(round((XB - X_FINE_IN) / H))
n_bend = 24 if FINE else 20
n_fo = int(round((Z_FINE_OUT - RB) / H))
n_out, g_out = n_graded(RB + L_OUT - Z_FINE_OUT, H, 0.025 if FINE else 0.030)
# (cells, axial grading last/first) per segment
segments = [(n_in, 1.0 / g_in), (n_fi, 1.0), (n_bend, 1.0), (n_fo, 1.0), (n_out, g_out)]
BEND_SEG = 2

def add(p, s, v):
    return tuple(p[i] + s * v[i] for i in range(3))

def sec_points(c, e1, e2):
    pts = []
    signs = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
    for s1, s2 in signs:
        pts.append(add(add(c, s1 * A, e1), s2 * A, e2))
    for s1, s2 in signs:
        f = RP / math.sqrt(2)
        pts.append(add(add(c, s1 * f, e1), s2 * f, e2))
    return pts

def wall_mids(c, e1, e2):
    # midpoints of wall arcs 4-5, 5-6, 6-7, 7-4 : directions -e2, +e1, +e2, -e1
    return [add(c, -RP, e2), add(c, RP, e1), add(c, RP, e2), add(c, -RP, e1)]

def fmt(p):
    return "(%.9g %.9g %.9g)" % tuple(0.0 if abs(x) < 1e-15 else x for x in p)

def header(cls, obj, loc):
    return ("FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
            "    class       %s;\n    location    \"%s\";\n    object      %s;\n}\n\n" % (cls, loc, obj))

def block_mesh():
    verts = []
    for c, e1, e2 in sections:
        verts += sec_points(c, e1, e2)
    blocks, edges = [], []
    for k, (c, e1, e2) in enumerate(sections):
        m = wall_mids(c, e1, e2)
        b = 8 * k
        for j in range(4):
            edges.append("    arc %d %d %s" % (b + 4 + j, b + 4 + (j + 1) % 4, fmt(m[j])))
    # bend longitudinal arcs, through the 45-degree point
    cm, e1m, e2m = bend_point(math.pi / 4), *frame('bend', math.pi / 4)
    mids = sec_points(cm, e1m, e2m)
    b0, b1 = 8 * BEND_SEG, 8 * (BEND_SEG + 1)
    for i in range(8):
        edges.append("    arc %d %d %s" % (b0 + i, b1 + i, fmt(mids[i])))
    # the 45-degree section's wall arcs are implied by the projection of the arcs above
    for s, (n, g) in enumerate(segments):
        a, b = 8 * s, 8 * (s + 1)
        blocks.append("    hex (%d %d %d %d %d %d %d %d) (%d %d %d) simpleGrading (1 1 %.6g)"
                      % (a, a + 1, a + 2, a + 3, b, b + 1, b + 2, b + 3, NC, NC, n, g))
        for j in range(4):
            j1 = (j + 1) % 4
            blocks.append("    hex (%d %d %d %d %d %d %d %d) (%d %d %d) simpleGrading (%.6g 1 %.6g)"
                          % (a + j, a + 4 + j, a + 4 + j1, a + j1, b + j, b + 4 + j, b + 4 + j1, b + j1,
                             NR, NC, n, GR, g))
    nlast = 8 * (len(sections) - 1)
    inlet = ["(0 3 2 1)"] + ["(%d %d %d %d)" % (j, (j + 1) % 4, 4 + (j + 1) % 4, 4 + j) for j in range(4)]
    outlet = ["(%d %d %d %d)" % (nlast, nlast + 1, nlast + 2, nlast + 3)] + [
        "(%d %d %d %d)" % (nlast + j, nlast + 4 + j, nlast + 4 + (j + 1) % 4, nlast + (j + 1) % 4) for j in range(4)]
    wall = []
    for s in range(len(segments)):
        a, b = 8 * s, 8 * (s + 1)
        for j in range(4):
            j1 = (j + 1) % 4
            wall.append("(%d %d %d %d)" % (a + 4 + j, a + 4 + j1, b + 4 + j1, b + 4 + j))
    out = header("dictionary", "blockMeshDict", "system")
    out += "scale 1;\n\nvertices\n(\n" + "\n".join("    " + fmt(v) for v in verts) + "\n);\n\n"
    out += "blocks\n(\n" + "\n".join(blocks) + "\n);\n\n"
    out += "edges\n(\n" + "\n".join(edges) + "\n);\n\n"
    def patch(name, typ, faces):
        return "    %s\n    {\n        type %s;\n        faces\n        (\n%s\n        );\n    }\n" % (
            name, typ, "\n".join("            " + f for f in faces))
    out += "boundary\n(\n" + patch("inlet", "patch", inlet) + patch("outlet", "patch", outlet) + \
           patch("wall", "wall", wall) + ");\n\nmergePatchPairs\n(\n);\n"
    return out

# ---------------------------------------------------------------- fields
I_TURB = 0.05
L_MIX = 0.07 * D
K_IN = 1.5 * (I_TURB * U0) ** 2
EPS_IN = 0.09 ** 0.75 * K_IN ** 1.5 / L_MIX

def field(name, cls, dims, internal, inlet, outlet, wall):
    out = header(cls, name, "0")
    out += "dimensions      %s;\n\ninternalField   %s;\n\nboundaryField\n{\n" % (dims, internal)
    for p, body in (("inlet", inlet), ("outlet", outlet), ("wall", wall)):
        out += "    %s\n    {\n%s\n    }\n" % (p, "\n".join("        " + l for l in body))
    return out + "}\n"

def fields():
    f = {}
    f["U"] = field("U", "volVectorField", "[0 1 -1 0 0 0 0]", "uniform (0 0 0)",
                   ["type fixedValue;", "value uniform (%g 0 0);" % U0],
                   ["type inletOutlet;", "inletValue uniform (0 0 0);", "value uniform (0 0 0);"],
                   ["type noSlip;"])
    f["p"] = field("p", "volScalarField", "[0 2 -2 0 0 0 0]", "uniform 0",
                   ["type zeroGradient;"], ["type fixedValue;", "value uniform 0;"], ["type zeroGradient;"])
    f["k"] = field("k", "volScalarField", "[0 2 -2 0 0 0 0]", "uniform %.6g" % K_IN,
                   ["type turbulentIntensityKineticEnergyInlet;", "intensity %g;" % I_TURB,
                    "value uniform %.6g;" % K_IN],
                   ["type inletOutlet;", "inletValue uniform %.6g;" % K_IN, "value uniform %.6g;" % K_IN],
                   ["type kqRWallFunction;", "value uniform %.6g;" % K_IN])
    f["epsilon"] = field("epsilon", "volScalarField", "[0 2 -3 0 0 0 0]", "uniform %.6g" % EPS_IN,
                   ["type turbulentMixingLengthDissipationRateInlet;", "mixingLength %g;" % L_MIX,
                    "value uniform %.6g;" % EPS_IN],
                   ["type inletOutlet;", "inletValue uniform %.6g;" % EPS_IN, "value uniform %.6g;" % EPS_IN],
                   ["type epsilonWallFunction;", "value uniform %.6g;" % EPS_IN])
    f["nut"] = field("nut", "volScalarField", "[0 2 -1 0 0 0 0]", "uniform 0",
                   ["type calculated;", "value uniform 0;"], ["type calculated;", "value uniform 0;"],
                   ["type nutkWallFunction;", "value uniform 0;"])
    return f

TRANSPORT = header("dictionary", "transportProperties", "constant") + \
    "transportModel  Newtonian;\n\nnu              %.6g;\n" % NU
TURB = header("dictionary", "turbulenceProperties", "constant") + \
    "simulationType RAS;\n\nRAS\n{\n    RASModel        kEpsilon;\n    turbulence      on;\n    printCoeffs     on;\n}\n"

SCHEMES = header("dictionary", "fvSchemes", "system") + """ddtSchemes { default steadyState; }

gradSchemes
{
    default         Gauss linear;
    grad(U)         cellLimited Gauss linear 1;
}

divSchemes
{
    default         none;
    div(phi,U)      bounded Gauss linearUpwind grad(U);
    div(phi,k)      bounded Gauss limitedLinear 1;
    div(phi,epsilon) bounded Gauss limitedLinear 1;
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}

laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
wallDist { method meshWave; }
"""

SOLUTION = header("dictionary", "fvSolution", "system") + """solvers
{
    p
    {
        solver          GAMG;
        tolerance       1e-08;
        relTol          0.05;
        smoother        GaussSeidel;
    }
    Phi
    {
        solver          GAMG;
        tolerance       1e-07;
        relTol          0.01;
        smoother        GaussSeidel;
    }
    "(U|k|epsilon)"
    {
        solver          smoothSolver;
        smoother        symGaussSeidel;
        tolerance       1e-08;
        relTol          0.1;
    }
}

potentialFlow
{
    nNonOrthogonalCorrectors 3;
}

SIMPLE
{
    nNonOrthogonalCorrectors 0;
    consistent      yes;
    residualControl
    {
        p               1e-5;
        U               1e-5;
        "(k|epsilon)"   1e-5;
    }
}

relaxationFactors
{
    equations
    {
        U               0.9;
        ".*"            0.8;
    }
}
"""

def plane(name, point, normal):
    return """    %s
    {
        type            surfaceFieldValue;
        libs            ("libfieldFunctionObjects.so");
        writeControl    writeTime;
        log             false;
        writeFields     false;
        regionType      sampledSurface;
        name            %s;
        sampledSurfaceDict
        {
            type        cuttingPlane;
            planeType   pointAndNormal;
            pointAndNormalDict { point %s; normal %s; }
            interpolate false;
        }
        operation       areaAverage;
        fields          (p);
    }
""" % (name, name, fmt(point), fmt(normal))

# pressure stations: name -> (point, normal). Offsets of 0.1 mm keep the bend-entry and
# bend-exit planes off the block faces.
P_STATIONS = [("px_m0p90", (-0.90, 0, 0), (1, 0, 0)), ("px_m0p70", (-0.70, 0, 0), (1, 0, 0)),
              ("px_m0p50", (-0.50, 0, 0), (1, 0, 0)), ("px_m0p30", (-0.30, 0, 0), (1, 0, 0)),
              ("px_m0p10", (-0.10, 0, 0), (1, 0, 0)), ("px_0p05", (0.05, 0, 0), (1, 0, 0)),
              ("px_0p20", (0.20, 0, 0), (1, 0, 0)), ("px_0p35", (0.35, 0, 0), (1, 0, 0)),
              ("px_0p4999", (0.4999, 0, 0), (1, 0, 0)),
              ("pz_0p0501", (0.55, 0, 0.0501), (0, 0, 1)), ("pz_0p10", (0.55, 0, 0.10), (0, 0, 1)),
              ("pz_0p20", (0.55, 0, 0.20), (0, 0, 1)), ("pz_0p30", (0.55, 0, 0.30), (0, 0, 1)),
              ("pz_0p50", (0.55, 0, 0.50), (0, 0, 1)), ("pz_0p70", (0.55, 0, 0.70), (0, 0, 1)),
              ("pz_0p90", (0.55, 0, 0.90), (0, 0, 1)), ("pz_1p00", (0.55, 0, 1.00), (0, 0, 1))]

NPTS = 41
PROFILE_STATIONS = (1, 3, 5, 10)            # diameters past the bend exit
SECONDARY_STATIONS = (0.5, 1, 2, 4, 8)      # cross-sections for the secondary (in-plane) flow
SECONDARY_SPACING = 0.001                   # m: a uniform square lattice, so the point mean is
                                            # the area mean
SECONDARY_RMAX = 0.98                       # of the radius: off the first-cell wall values

def secondary_points(z):
    n = int(RP / SECONDARY_SPACING)
    pts = []
    for i in range(-n, n + 1):
        for j in range(-n, n + 1):
            x, y = (i + 0.5) * SECONDARY_SPACING, (j + 0.5) * SECONDARY_SPACING
            if x * x + y * y <= (SECONDARY_RMAX * RP) ** 2:
                pts.append("(%.6g %.6g %.6g)" % (XB + RB + x, y, z))
    return " ".join(pts)

def secondary_sets():
    return "\n".join("            section_%sD { type cloud; axis xyz; points (%s); }"
                     % (("%g" % st).replace(".", "p"), secondary_points(RB + st * D))
                     for st in SECONDARY_STATIONS)

def sample_sets():
    sets = []
    eps = 1e-5   # keep the end points inside the domain
    for st in PROFILE_STATIONS:
        z = RB + st * D
        sets.append("            bend_plane_%dD { type uniform; axis xyz; start (%.6g 0 %.6g); end (%.6g 0 %.6g); nPoints %d; }"
                    % (st, XB + RB - RP + eps, z, XB + RB + RP - eps, z, NPTS))
        sets.append("            side_%dD { type uniform; axis xyz; start (%.6g %.6g %.6g); end (%.6g %.6g %.6g); nPoints %d; }"
                    % (st, XB + RB, -RP + eps, z, XB + RB, RP - eps, z, NPTS))
    return "\n".join(sets)

def control(end_time, write_interval):
    out = header("dictionary", "controlDict", "system") + """application     simpleFoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         %d;
deltaT          1;
writeControl    timeStep;
writeInterval   %d;
purgeWrite      2;
writeFormat     ascii;
writePrecision  8;
writeCompression off;
timeFormat      general;
timePrecision   6;
runTimeModifiable true;

functions
{
    residuals
    {
        type            solverInfo;
        libs            ("libutilityFunctionObjects.so");
        fields          (U p k epsilon);
        writeControl    timeStep;
        writeInterval   1;
    }
    yPlus
    {
        type            yPlus;
        libs            ("libfieldFunctionObjects.so");
        writeControl    writeTime;
    }
    profiles
    {
        type            sets;
        libs            ("libsampling.so");
        writeControl    writeTime;
        interpolationScheme cellPoint;
        setFormat       csv;
        fields          (U p k);
        sets
        (
%s
        );
    }
    profiles_cell
    {
        type            sets;
        libs            ("libsampling.so");
        writeControl    writeTime;
        interpolationScheme cell;
        setFormat       csv;
        fields          (U p k);
        sets
        (
%s
        );
    }
    sections
    {
        type            sets;
        libs            ("libsampling.so");
        writeControl    writeTime;
        interpolationScheme cell;
        setFormat       csv;
        fields          (U);
        sets
        (
%s
        );
    }
%s}
""" % (end_time, write_interval, sample_sets(), sample_sets(), secondary_sets(),
       "".join(plane(*s) for s in P_STATIONS))
    return out

DECOMP = header("dictionary", "decomposeParDict", "system") + \
    "numberOfSubdomains 2;\n\nmethod          manual;\n\ncoeffs { dataFile \"cellDecomposition\"; }\n"

def cell_decomposition():
    """blockMesh numbers the cells block by block: the inlet-leg blocks (segments 0, 1)
    go to processor 0, the bend and outlet leg to processor 1 (Debian's build has no scotch)."""
    ncs = NC * NC + 4 * NC * NR
    n0 = ncs * (segments[0][0] + segments[1][0])
    n = ncs * sum(m for m, _ in segments)
    out = header("labelList", "cellDecomposition", "constant") + "%d\n(\n" % n
    out += "0\n" * n0 + "1\n" * (n - n0) + ")\n"
    return out

def main():
    case = sys.argv[1] if len(sys.argv) > 1 else "case"
    end_time = int(sys.argv[2]) if len(sys.argv) > 2 and sys.argv[2].isdigit() else 3000
    for d in ("system", "constant", "0"):
        os.makedirs(os.path.join(case, d), exist_ok=True)
    files = {"system/blockMeshDict": block_mesh(), "system/fvSchemes": SCHEMES,
             "system/fvSolution": SOLUTION, "system/controlDict": control(end_time, 100),
             "system/decomposeParDict": DECOMP,
             "constant/transportProperties": TRANSPORT, "constant/turbulenceProperties": TURB}
    if "--decomp" in sys.argv:
        files["constant/cellDecomposition"] = cell_decomposition()
    for k, v in fields().items():
        files["0/" + k] = v
    for rel, text in files.items():
        with open(os.path.join(case, rel), "w") as fh:
            fh.write(text)
    ncs = NC * NC + 4 * NC * NR
    nl = sum(n for n, _ in segments)
    print("cells per section %d, axial cells %s = %d, total %d" % (ncs, [n for n, _ in segments], nl, ncs * nl))
    print("k_in %.5g  eps_in %.5g  nu %.6g" % (K_IN, EPS_IN, NU))

if __name__ == "__main__":
    main()
