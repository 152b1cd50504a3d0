#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""DEM stiffness-reduction benchmark harness (issue 10, DEM-only part).

One command runs a configuration matrix through the `elbow` binary:
  shear modulus G = 1e9 ... 1e5 Pa, each at the time step its energy test allows (the largest
  C of `elbow study timestep` with error < 0.05 %; where the 7 m/s energy test passes through
  the walls, C = 0.9), plus the paper's pair (G = 1e9 at 6.65e-7 s, G = 1e7 at 5e-6 s);
  cases: wall impact (1 m/s), energy test (7 m/s, e = 1) and a shortened dry H-V bend;
  threads: 1 and 2.
For each configuration: wall time, DEM steps, per-system cost, the case's figure (max
overlap, energy error, particles in the pipe) and its difference from the reference run
(G = 1e9 at the smallest C). Writes results.csv, results.json, report.md and PNG plots into
the results folder, with a progress line and an ETA. Each configuration runs --rounds times
(default 3) and the fastest round counts.

  /usr/bin/python3 bench/harness.py [--quick] [--out DIR] [--rounds N] [--elbow build/elbow]

--quick (CI, ctest `bench_harness_quick`): G = 1e9 and 1e7, 50 collisions, a 5 ms bend; it
checks that the harness works end to end (every run completed, every file written, every
figure finite), not any timing.
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import tempfile
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def elbow(binary, args):
    """Runs elbow; returns (exit code, output)."""
    p = subprocess.run([binary] + args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return p.returncode, p.stdout


def allowed_fractions(binary, moduli, collisions, out):
    """Largest accepted C per G from `elbow study timestep` (None where it passes through)."""
    fractions = ["0.2", "0.4", "0.6", "0.8", "0.9", "1.0", "1.2", "1.4", "1.6"]
    rc, text = elbow(binary, ["study", "timestep", "--out", out, "--collisions", str(collisions),
                              "--shear-modulus"] + [f"{g:g}" for g in moduli] + ["--fraction"] + fractions)
    if rc != 0:
        sys.exit(f"harness: elbow study timestep failed (exit {rc}):\n{text}")
    accepted = {}
    for m in re.finditer(r"G = ([0-9.e+-]+) Pa: C = ([0-9.e+-]+) -> dt", text):
        accepted[float(m.group(1))] = float(m.group(2))
    passes = {float(m.group(1)) for m in re.finditer(r"^\s*([0-9.e+-]+)\s+\S+\s+\S+\s+\d+\s+passes through",
                                                      text, re.M)}
    return {g: (None if g in passes or accepted.get(g, 0) == 0 else accepted[g]) for g in moduli}


def stiffest_sqrt_m_over_k(binary, scene, g):
    """min sqrt(m*/k_n) over the scene's contacts at shear modulus g (from `elbow check`)."""
    _, text = elbow(binary, ["check", scene, "--set", f"material.particle.shear_modulus={g:g}",
                             "--set", f"material.wall.shear_modulus={g:g}"])
    values = [float(v) for v in re.findall(r"sqrt\(m\*/k_n\)\s+([0-9.e+-]+) s", text)]
    if not values:
        sys.exit(f"harness: no sqrt(m*/k_n) in `elbow check {scene}`:\n{text}")
    return min(values)


CASES = {
    # name: scene, extra overrides, (figure name, how to read it from summary.json)
    "wall_impact": ("scenes/wall_impact.toml", [],
                    ("max_overlap_percent_of_diameter", lambda s: s["metrics"]["max_overlap_percent_of_diameter"])),
    "energy_test": ("scenes/energy_test.toml", [],
                    ("energy_error_percent", lambda s: s["metrics"]["energy_error_percent"])),
    "hv_bend_dry": ("scenes/hv_bend_dry.toml", [],
                    ("max_overlap_ratio", lambda s: s["stability"]["max_overlap_ratio"])),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="CI mode: small matrix, checks only")
    ap.add_argument("--out", default=None, help="results folder (default bench/results/harness[_quick])")
    ap.add_argument("--elbow", default=os.path.join(ROOT, "build", "elbow"))
    ap.add_argument("--bend-duration", type=float, default=None, help="simulated time of the bend case, s")
    ap.add_argument("--keep-runs", action="store_true", help="keep each run's output folder under OUT/runs")
    ap.add_argument("--rounds", type=int, default=None,
                    help="runs of each configuration; the fastest counts (default 3, --quick 1)")
    a = ap.parse_args()
    out = a.out or os.path.join(ROOT, "bench", "results", "harness_quick" if a.quick else "harness")
    os.makedirs(out, exist_ok=True)
    moduli = [1e9, 1e7] if a.quick else [1e9, 1e8, 1e7, 1e6, 1e5]
    collisions = 50 if a.quick else 500
    bend_duration = a.bend_duration or (0.005 if a.quick else 0.05)
    reference_c = 0.4 if a.quick else 0.2
    rounds = a.rounds or (1 if a.quick else 3)

    t_start = time.time()
    print(f"harness: energy test for the allowed time step at G = {', '.join(f'{g:g}' for g in moduli)} Pa",
          flush=True)
    study_dir = tempfile.mkdtemp(prefix="elbow_harness_study_")
    allowed = allowed_fractions(a.elbow, moduli, collisions, study_dir)
    shutil.rmtree(study_dir, ignore_errors=True)

    # Configurations: (label, G, C, how C was chosen).
    configs = [("reference", 1e9, reference_c, f"smallest C ({reference_c})")]
    for g in moduli:
        c = allowed[g]
        configs.append((f"G={g:g}", g, c if c else 0.9,
                        "energy test" if c else "C = 0.9 (the 7 m/s energy test passes through)"))
    paper = [("paper G=1e9", 1e9, None, "paper: 6.65e-7 s"), ("paper G=1e7", 1e7, None, "paper: 5e-6 s")]
    paper_dt = {"paper G=1e9": 6.65e-7, "paper G=1e7": 5e-6}
    if not a.quick:
        configs += paper

    runs_dir = os.path.join(out, "runs") if a.keep_runs else tempfile.mkdtemp(prefix="elbow_harness_")
    runs = []
    for label, g, c, why in configs:
        for case, (scene, extra, _) in CASES.items():
            scene_path = os.path.join(ROOT, scene)
            sqrt_mk = stiffest_sqrt_m_over_k(a.elbow, scene_path, g)
            dt = paper_dt[label] if label in paper_dt else c * sqrt_mk
            for threads in (1, 2):
                if label == "reference" and threads == 2:
                    continue
                runs.append(dict(label=label, case=case, scene=scene_path, extra=extra, G=g,
                                 C=dt / sqrt_mk, dt=dt, why=why, threads=threads))

    rows = []
    profiles = {}  # (case, config, threads) -> {system: seconds}
    done_seconds = 0.0
    for k, r in enumerate(runs):
        eta = "" if k == 0 else f", ETA {done_seconds / k * (len(runs) - k):.0f} s"
        print(f"[{k + 1}/{len(runs)}] {r['case']} {r['label']} dt = {r['dt']:.3g} s "
              f"(C = {r['C']:.3g}), {r['threads']} thread(s){eta}", flush=True)
        run_dir = os.path.join(runs_dir, f"{r['case']}_{r['label'].replace(' ', '_')}_t{r['threads']}")
        args = ["run", r["scene"], "--quiet", "--threads", str(r["threads"]), "--out", run_dir,
                "--set", f"material.particle.shear_modulus={r['G']:g}",
                "--set", f"material.wall.shear_modulus={r['G']:g}",
                "--set", f"dem.dt={r['dt']:.17g}", "--set", "dem.allow_unstable=true"] + r["extra"]
        if r["case"] == "hv_bend_dry":
            args += ["--set", f"scene.duration={bend_duration:g}"]
        # On a shared machine the fastest of a few rounds is the least disturbed figure.
        t0 = time.time()
        s, rc, text = {}, 0, ""
        for _ in range(rounds):
            rc, text = elbow(a.elbow, args)
            summary_path = os.path.join(run_dir, "summary.json")
            this = json.load(open(summary_path)) if os.path.exists(summary_path) else {}
            if rc != 0 or not s or this.get("wall_time", 1e300) < s.get("wall_time", 1e300):
                s = this
            if rc != 0:
                break
        done_seconds += time.time() - t0
        figure_name, figure = CASES[r["case"]][2]
        row = dict(case=r["case"], config=r["label"], G_Pa=r["G"], C=r["C"], dt_s=r["dt"],
                   dt_from=r["why"], threads=r["threads"], exit_code=rc, status=s.get("status", "missing"),
                   wall_s=s.get("wall_time", float("nan")), dem_steps=s.get("steps", 0),
                   escapes=s.get("stability", {}).get("escapes", 0),
                   figure=figure_name,
                   # A particle that passed through a wall has no meaningful figure.
                   value=figure(s) if s.get("status") == "completed" and not
                   s["stability"]["escapes"] else float("nan"),
                   top_systems="; ".join(f"{e['system']} {e['seconds']:.3g}"
                                         for e in sorted(s.get("profile", []), key=lambda e: -e["seconds"])[:3]))
        profiles[(r["case"], r["label"], r["threads"])] = {e["system"]: e["seconds"] for e in s.get("profile", [])}
        if rc != 0:
            print(f"  exit {rc}: {text.strip().splitlines()[-1] if text.strip() else ''}", flush=True)
        rows.append(row)

    if not a.keep_runs:
        shutil.rmtree(runs_dir, ignore_errors=True)

    # Errors and speedups against the reference run of the same case.
    for row in rows:
        ref = next(x for x in rows if x["case"] == row["case"] and x["config"] == "reference")
        row["error_vs_reference"] = row["value"] - ref["value"]
        one = next((x for x in rows if x["case"] == row["case"] and x["config"] == row["config"]
                    and x["threads"] == 1), row)
        row["speedup_vs_reference"] = ref["wall_s"] / row["wall_s"] if row["wall_s"] > 0 else float("nan")
        row["ideal_speedup"] = row["dt_s"] / ref["dt_s"]
        row["speedup_2_threads"] = one["wall_s"] / row["wall_s"] if row["wall_s"] > 0 else float("nan")

    fields = list(rows[0].keys())
    with open(os.path.join(out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    json.dump(dict(quick=a.quick, moduli=moduli, allowed_C={f"{g:g}": allowed[g] for g in moduli},
                   rows=rows), open(os.path.join(out, "results.json"), "w"), indent=2)

    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                            text=True).stdout.strip()
    md = ["# DEM stiffness-reduction benchmark", "",
          f"`/usr/bin/python3 bench/harness.py{' --quick' if a.quick else ''}` at commit {commit} on "
          f"{os.cpu_count()} cores — {len(rows)} configurations, best of {rounds} round(s) each, "
          f"{time.time() - t_start:.0f} s. Speedup and ideal "
          "(Δt ratio) are against the reference run of the same case (G = 1e9, smallest C, 1 thread). "
          "Allowed C per G (energy test, error < 0.05 %): "
          + ", ".join(f"{g:g} Pa: {allowed[g] if allowed[g] else 'passes through (0.9 used)'}" for g in moduli)
          + ". A value of nan: a particle passed through a wall. The wall-impact runs last "
          "well under 0.1 s, so their wall times are noise.", "",
          "| case | config | G [Pa] | C | Δt [s] | threads | wall [s] | steps | figure | value | "
          "− reference | speedup | ideal |", "|" + "---|" * 13]
    for r in rows:
        md.append(f"| {r['case']} | {r['config']} | {r['G_Pa']:g} | {r['C']:.3g} | {r['dt_s']:.3g} | "
                  f"{r['threads']} | {r['wall_s']:.3g} | {r['dem_steps']} | {r['figure']} | "
                  f"{r['value']:.4g} | {r['error_vs_reference']:.3g} | {r['speedup_vs_reference']:.3g} | "
                  f"{r['ideal_speedup']:.3g} |")
    md += ["", "![error against run time](error_vs_time.png)", "", "![speedup](speedup.png)", "",
           "![per-system cost](system_costs.png)", ""]
    open(os.path.join(out, "report.md"), "w").write("\n".join(md))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(CASES), figsize=(4.5 * len(CASES), 3.6))
    for ax, case in zip(axes, CASES):
        pts = [r for r in rows if r["case"] == case and r["threads"] == 1]
        ax.scatter([r["wall_s"] for r in pts], [abs(r["error_vs_reference"]) for r in pts])
        for r in pts:
            ax.annotate(r["config"], (r["wall_s"], abs(r["error_vs_reference"])), fontsize=7)
        # Pareto front: the configurations no other beats in both run time and error.
        front = sorted((r["wall_s"], abs(r["error_vs_reference"])) for r in pts
                       if math.isfinite(r["error_vs_reference"]))
        best, line = float("inf"), []
        for t, e in front:
            if e < best:
                best = e
                line.append((t, e))
        if line:
            ax.step([t for t, _ in line], [e for _, e in line], where="post", color="C1", label="Pareto front")
            ax.legend(fontsize=7)
        ax.set_xscale("log")
        ax.set_xlabel("wall time [s], 1 thread")
        ax.set_ylabel(f"|{CASES[case][2][0]} − reference|")
        ax.set_title(case)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "error_vs_time.png"), dpi=110)
    fig, axes = plt.subplots(1, len(CASES), figsize=(4.5 * len(CASES), 3.6))
    for ax, case in zip(axes, CASES):
        pts = [r for r in rows if r["case"] == case and r["threads"] == 1 and r["config"] != "reference"]
        x = range(len(pts))
        ax.bar([i - 0.2 for i in x], [r["speedup_vs_reference"] for r in pts], 0.4, label="measured")
        ax.bar([i + 0.2 for i in x], [r["ideal_speedup"] for r in pts], 0.4, label="ideal (Δt ratio)")
        ax.set_xticks(list(x), [r["config"] for r in pts], rotation=45, fontsize=7)
        ax.set_yscale("log")
        ax.set_title(case)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "speedup.png"), dpi=110)
    # Per-system cost of each configuration, stacked (1 thread).
    fig, axes = plt.subplots(1, len(CASES), figsize=(4.5 * len(CASES), 3.6))
    for ax, case in zip(axes, CASES):
        labels = [c[0] for c in configs]
        systems = sorted({k for (cs, _, t), prof in profiles.items() if cs == case and t == 1 for k in prof})
        # Shares of each run's system time (a log scale would distort a stack); the total on top.
        totals = [sum(profiles.get((case, lab, 1), {}).values()) or 1.0 for lab in labels]
        bottom = [0.0] * len(labels)
        for sys_name in systems:
            h = [profiles.get((case, lab, 1), {}).get(sys_name, 0.0) / t for lab, t in zip(labels, totals)]
            ax.bar(range(len(labels)), h, bottom=bottom, label=sys_name)
            bottom = [b + x for b, x in zip(bottom, h)]
        for i, t in enumerate(totals):
            ax.text(i, 1.01, f"{t:.2g} s", ha="center", fontsize=6)
        ax.set_xticks(range(len(labels)), labels, rotation=45, fontsize=7)
        ax.set_ylim(0, 1.08)
        ax.set_ylabel("share of system time, 1 thread")
        ax.set_title(case)
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "system_costs.png"), dpi=110)
    print(f"harness: wrote {out}/results.csv, results.json, report.md, error_vs_time.png, speedup.png, system_costs.png "
          f"({time.time() - t_start:.0f} s)")

    if a.quick:  # end-to-end checks, not timings
        problems = [f"{r['case']} {r['config']} t{r['threads']}: status {r['status']}, exit {r['exit_code']}"
                    for r in rows if r["status"] != "completed" or r["exit_code"] != 0]
        problems += [f"{r['case']} {r['config']}: non-finite figure" for r in rows
                     if not all(math.isfinite(r[k]) for k in ("value", "wall_s", "speedup_vs_reference"))]
        problems += [f"missing {f}" for f in ("results.csv", "results.json", "report.md",
                                              "error_vs_time.png", "speedup.png", "system_costs.png")
                     if not os.path.exists(os.path.join(out, f)) or not os.path.getsize(os.path.join(out, f))]
        expected = len(CASES) * (1 + 2 * len(moduli))
        if len(rows) != expected:
            problems.append(f"{len(rows)} runs, expected {expected}")
        if problems:
            sys.exit("harness --quick FAILED:\n  " + "\n  ".join(problems))
        print("harness --quick: ok")


if __name__ == "__main__":
    main()
