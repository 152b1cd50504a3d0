#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Benchmark harness: speedup from stiffness reduction and model simplification, against
the accuracy each costs (issue 10).

One command runs a configuration matrix through the `elbow` binary:
  stiffness: shear modulus G = 1e9 ... 1e5 Pa, each at the time step its energy test allows
    (the largest C of `elbow study timestep` with error < 0.05 %; where the 7 m/s energy test
    passes through the walls, C = 0.9), plus the paper's pair (G = 1e9 at 6.65e-7 s, G = 1e7
    at 5e-6 s);
  cases: wall impact (1 m/s), energy test (7 m/s, e = 1), a shortened dry H-V bend, and a
    shortened coupled H-V bend (scenes/hv_bend.toml, 0.6 s, probes from 0.3 s) in both gas
    models (traditional, simplified); the full 3 s bend cases with --full;
  threads: 1 and 2; seeds: the coupled case's G = 1e7 traditional run again with other
    seeds (--seeds), whose spread tells an error from noise;
  gas turbulence closure (--closures mixing_length,k_epsilon): each closure beyond the first
    runs the coupled case's paper configuration in both models and every seed (and the --full
    cases), so its error against the reference sits beside its own seed spread.
For each configuration: wall time, DEM and gas steps, per-system cost, the case's figures
(max overlap, energy error; coupled: residence time, mean particle speed at each probe,
cross-section distributions) and their errors against the reference run (G = 1e9 at the
smallest C; coupled: G = 1e9 traditional at the allowed time step, the smallest in the
matrix). The report gives the speedup of each shortcut alone and combined against the ideal
(the Δt ratio), where the time goes, and the error beside the seed-to-seed spread.
Writes results.csv, results.json, report.md and PNG plots into the results folder, with a
progress line and an ETA. DEM-only runs are repeated --rounds times (default 3) and the
fastest counts; coupled runs take tens of seconds and run once.

  /usr/bin/python3 bench/harness.py [--quick] [--full] [--out DIR] [--rounds N] [--seeds N]
                                    [--closures mixing_length,k_epsilon]
                                    [--elbow build/elbow] [--keep-runs [--resume]]

--quick (CI, ctest `bench_harness_quick`): G = 1e9 and 1e7, 50 collisions, a 5 ms dry bend
and a shortened coupled bend (0.2 m inlet leg, 0.55 m outlet leg, 0.2 s, 10 mm gas cells);
it checks that the harness works end to end (every run completed, every file written,
every figure finite), not any timing.
"""
import argparse
import csv
import functools
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness_report  # noqa: E402
from harness_cases import (COUPLED, DEM_CASES, FULL_CASES, coupled_time_step, l1, probe_figures,  # noqa: E402
                           read_summary)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAPER_DT = {1e9: 6.65e-7, 1e7: 5e-6}  # Du et al. 2015, Section 3


BASE_CLOSURE = "mixing_length"  # the scenes' closure: the matrix and the references use it
CLOSURES = ("mixing_length", "k_epsilon", "laminar")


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


@functools.lru_cache(maxsize=None)
def stiffest_sqrt_m_over_k(binary, scene, g, extra):
    """min sqrt(m*/k_n) over the scene's contacts at shear modulus g (from `elbow check`;
    extra: a tuple of arguments; cached, as every configuration of a case asks again)."""
    _, text = elbow(binary, ["check", scene, "--set", f"material.particle.shear_modulus={g:g}",
                             "--set", f"material.wall.shear_modulus={g:g}"] + list(extra))
    values = [float(v) for v in re.findall(r"sqrt\(m\*/k_n\)\s+([0-9.e+-]+) s", text)]
    if not values:
        sys.exit(f"harness: no sqrt(m*/k_n) in `elbow check {scene}`:\n{text}")
    return min(values)


def sets(*pairs):
    out = []
    for k, v in pairs:
        out += ["--set", f"{k}={v}"]
    return out


def coupled_overrides(quick, duration):
    """The shortened coupled H-V bend: probes from half the run (the pipe fills from 0.1 s)."""
    if quick:  # shorter legs and coarser cells: particles reach the outlet within 0.2 s
        return sets(("scene.duration", 0.2), ("inlet.start", 0.0), ("geometry.segment[0].length", 0.2),
                    ("geometry.segment[2].length", 0.55), ("gas.cell_size", 0.01),
                    *[(f"probe[{k}].t_start", 0.02) for k in range(3)])
    return sets(("scene.duration", duration), *[(f"probe[{k}].t_start", duration / 2) for k in range(3)])


def build_runs(a, moduli, allowed, reference_c):
    """Every run of the matrix: a dict of its case, configuration and elbow arguments."""
    configs = [("reference", 1e9, reference_c, f"smallest C ({reference_c})")]
    for g in moduli:
        c = allowed[g]
        configs.append((f"G={g:g}", g, c if c else 0.9,
                        "energy test" if c else "C = 0.9 (the 7 m/s energy test passes through)"))
    if not a.quick:
        configs += [(f"paper G={g:g}", g, None, f"paper: {dt:g} s") for g, dt in PAPER_DT.items()]
    runs = []

    def add(case, label, g, dt, sqrt_mk, why, extra, model=None, threads=1, seed=1, closure=BASE_CLOSURE):
        runs.append(dict(case=case.name, config=label, G=g, dt=dt, C=dt / sqrt_mk, why=why, model=model,
                         threads=threads, seed=seed, scene=os.path.join(ROOT, case.scene), extra=extra,
                         coupled=case.coupled, closure=closure))

    for case in DEM_CASES:
        extra = sets(("scene.duration", a.bend_duration)) if case.name == "hv_bend_dry" else []
        for label, g, c, why in configs:
            sqrt_mk = stiffest_sqrt_m_over_k(a.elbow, os.path.join(ROOT, case.scene), g, tuple(extra))
            dt = PAPER_DT[g] if label.startswith("paper") else c * sqrt_mk
            for threads in ((1,) if label == "reference" else (1, 2)):
                add(case, label, g, dt, sqrt_mk, why, extra, threads=threads)

    # Coupled: the reference is G = 1e9 traditional at its allowed step (no C = 0.2 run: at
    # ~9 million DEM steps it would take longer than the rest of the matrix).
    base = coupled_overrides(a.quick, a.coupled_duration)
    gas_dt = 5e-4
    coupled_configs = [("reference", 1e9, allowed[1e9] or 0.9, "G = 1e9 at its allowed C")]
    coupled_configs += [c for c in configs if c[0] != "reference"]
    if a.quick:  # the reference and G = 1e7 only
        coupled_configs = [c for c in coupled_configs if c[0] in ("reference", "G=1e+07")]
    for label, g, c, why in coupled_configs:
        sqrt_mk = stiffest_sqrt_m_over_k(a.elbow, os.path.join(ROOT, COUPLED.scene), g, tuple(base))
        dt, refresh = coupled_time_step(PAPER_DT[g] if label.startswith("paper") else c * sqrt_mk, gas_dt)
        extra = base + sets(("coupling.refresh_steps", refresh))
        for model in ("traditional", "simplified"):
            for threads in (1, 2):
                if label == "reference" and (model, threads) != ("traditional", 1):
                    continue
                add(COUPLED, label, g, dt, sqrt_mk, why + f", {refresh} sub-steps per refresh", extra,
                    model=model, threads=threads)
    # Seed spread: the scenes' own configuration (paper G = 1e7) with other seeds.
    spread_label = "G=1e+07" if a.quick else "paper G=1e+07"
    seed_run = next(r for r in runs if r["case"] == COUPLED.name and r["config"] == spread_label
                    and r["model"] == "traditional" and r["threads"] == 2)
    for seed in range(2, a.seeds + 1):
        runs.append(dict(seed_run, seed=seed))
    # Other closures: the same configuration, both models, every seed.
    for closure in a.closures[1:]:
        for model in ("traditional", "simplified"):
            for seed in range(1, a.seeds + 1):
                runs.append(dict(seed_run, model=model, seed=seed, closure=closure))
    if a.full:  # the full 3 s cases as the scenes stand, both models, 2 threads
        for case in FULL_CASES:
            sqrt_mk = stiffest_sqrt_m_over_k(a.elbow, os.path.join(ROOT, case.scene), 1e7, ())
            for closure in a.closures:
                for model in ("traditional", "simplified"):
                    add(case, "paper G=1e+07", 1e7, 5e-6, sqrt_mk, "the scene as it stands", [], model=model,
                        threads=2, closure=closure)
    return runs


def run_args(r, out_dir):
    args = ["run", r["scene"], "--quiet", "--threads", str(r["threads"]), "--out", out_dir, "--force",
            "--set", f"material.particle.shear_modulus={r['G']:g}",
            "--set", f"material.wall.shear_modulus={r['G']:g}",
            "--set", f"dem.dt={r['dt']:.17g}", "--set", "dem.allow_unstable=true"] + r["extra"]
    if r["model"]:
        args += ["--set", f"gas.model={r['model']}"]
    if r["seed"] != 1:
        args += ["--set", f"scene.seed={r['seed']}"]
    if r.get("closure", BASE_CLOSURE) != BASE_CLOSURE:
        args += ["--set", f"gas.turbulence=\"{r['closure']}\""]
    return args


def cost_weight(r):
    """A rough cost of a run for the ETA: DEM steps, and gas steps for the coupled case."""
    return 1.0 / r["dt"] + (2000.0 / 5e-4 if r["coupled"] else 0.0)


def execute(a, runs, runs_dir, rounds):
    rows, rate = [], {}  # rate: seconds per cost weight, per case
    for k, r in enumerate(runs):
        remaining = sum(cost_weight(x) * rate.get(x["case"], max(rate.values(), default=0.0))
                        for x in runs[k:])
        eta = f", ETA {remaining:.0f} s" if rate else ""
        model = f" {r['model']}" if r["model"] else ""
        seed = f" seed {r['seed']}" if r["seed"] != 1 else ""
        closure = f" {r['closure']}" if r.get("closure", BASE_CLOSURE) != BASE_CLOSURE else ""
        print(f"[{k + 1}/{len(runs)}] {r['case']} {r['config']}{model}{closure}{seed} dt = {r['dt']:.4g} s "
              f"(C = {r['C']:.3g}), {r['threads']} thread(s){eta}", flush=True)
        tag = f"{r['case']}_{r['config'].replace(' ', '_')}_{r['model'] or 'dem'}_t{r['threads']}_s{r['seed']}"
        if closure:
            tag += f"_{r['closure']}"
        run_dir = os.path.join(runs_dir, tag)
        t0 = time.time()
        best, rc, text, probes = {}, 0, "", {}
        kept = os.path.join(run_dir, "harness_best.json")  # the counted round's summary and probes
        if a.resume and os.path.exists(kept):
            saved = json.load(open(kept))
            if saved["args"] == run_args(r, run_dir):
                print("  (kept from an earlier harness run)", flush=True)
                rows.append(make_row(r, saved["exit_code"], saved["summary"],
                                     {float(k): v for k, v in saved["probes"].items()}, saved.get("load", math.nan)))
                continue
        # On a shared machine the fastest of a few rounds is the least disturbed figure; the
        # 1-minute load average before the run says whether another process held a core.
        load = os.getloadavg()[0]
        for _ in range(1 if r["coupled"] else rounds):
            rc, text = elbow(a.elbow, run_args(r, run_dir))
            this = read_summary(run_dir)
            if rc != 0 or not best or this.get("wall_time", 1e300) < best.get("wall_time", 1e300):
                best = this
                probes = probe_figures(run_dir)
            if rc != 0:
                break
        if os.path.isdir(run_dir):
            json.dump(dict(args=run_args(r, run_dir), exit_code=rc, summary=best, probes=probes, load=load),
                      open(kept, "w"))
        elapsed = time.time() - t0
        old = rate.get(r["case"])
        rate[r["case"]] = elapsed / cost_weight(r) if old is None else 0.5 * (old + elapsed / cost_weight(r))
        if rc != 0:
            print(f"  exit {rc}: {text.strip().splitlines()[-1] if text.strip() else ''}", flush=True)
        rows.append(make_row(r, rc, best, probes, load))
    return rows


def make_row(r, rc, s, probes, load):
    completed = s.get("status") == "completed"
    escapes = s.get("stability", {}).get("escapes", 0)
    case = next(c for c in DEM_CASES + [COUPLED] + FULL_CASES if c.name == r["case"])
    figures = {}
    for name, read in case.figures.items():
        try:  # a particle that passed through a wall leaves no meaningful figure
            figures[name] = read(s, None) if completed and not escapes else math.nan
        except (KeyError, TypeError, ValueError):
            figures[name] = math.nan
    if case.coupled:
        for station, p in sorted(probes.items()):
            figures[f"speed_yD{station:g}_m_s"] = p["speed"] if completed and not escapes else math.nan
    dem_steps = round(s.get("simulated_time", 0.0) / r["dt"]) if s else 0
    return dict(case=r["case"], config=r["config"], model=r["model"] or "",
                closure=r.get("closure", BASE_CLOSURE), G_Pa=r["G"], C=r["C"],
                dt_s=r["dt"], dt_from=r["why"], threads=r["threads"], seed=r["seed"], load_before=load, exit_code=rc,
                status=s.get("status", "missing"), wall_s=s.get("wall_time", math.nan),
                dem_steps=dem_steps, gas_steps=s.get("gas", {}).get("steps", 0) if case.coupled else 0,
                escapes=escapes, max_overlap_ratio=s.get("stability", {}).get("max_overlap_ratio", math.nan),
                figures=figures,
                distributions={f"{st:g}": p["pct"] for st, p in probes.items() if st in case.stations},
                profile={e["system"]: e["seconds"] for e in s.get("profile", [])})


def is_reference(row):
    return row["config"] == "reference" and row["threads"] == 1 and row["seed"] == 1 and \
        row["closure"] == BASE_CLOSURE


def add_errors(rows):
    """Each row's figures minus its case's reference, and L1 of its distributions from the
    reference's; the seed spread (mean pairwise difference) of every figure."""
    for row in rows:
        ref = next((x for x in rows if x["case"] == row["case"] and is_reference(x)), None)
        if ref is None:  # --full cases: against the traditional model of the same case
            ref = next(x for x in rows if x["case"] == row["case"] and x["model"] == "traditional"
                       and x["closure"] == BASE_CLOSURE)
        row["reference"] = f"{ref['config']} {ref['model']}".strip()
        row["errors"] = {k: v - ref["figures"].get(k, math.nan) for k, v in row["figures"].items()}
        for st, p in row["distributions"].items():
            q = ref["distributions"].get(st)
            row["errors"][f"L1_yD{st}"] = l1(p, q) if q else math.nan
        row["speedup_vs_reference"] = ref["wall_s"] / row["wall_s"] if row["wall_s"] > 0 else math.nan
        row["ideal_speedup"] = row["dt_s"] / ref["dt_s"]
    spread = {}  # per case (and closure, and model where a closure runs both), over its seeds
    groups = {}
    for r in rows:
        if r["seed"] != 1:
            key = r["case"] if r["closure"] == BASE_CLOSURE else f"{r['case']} {r['closure']} {r['model']}"
            groups.setdefault(key, []).append(r)
    for key, seeds in sorted(groups.items()):
        case = seeds[0]["case"]
        first = next(r for r in rows if r["case"] == case and r["seed"] == 1 and r["config"] == seeds[0]["config"]
                     and r["model"] == seeds[0]["model"] and r["threads"] == seeds[0]["threads"]
                     and r["closure"] == seeds[0]["closure"])
        group = [first] + seeds
        pairs = [(x, y) for i, x in enumerate(group) for y in group[i + 1:]]
        out = {k: sum(abs(x["figures"][k] - y["figures"][k]) for x, y in pairs) / len(pairs)
               for k in first["figures"]}
        for st in first["distributions"]:
            out[f"L1_yD{st}"] = sum(l1(x["distributions"][st], y["distributions"].get(st, []))
                                    for x, y in pairs) / len(pairs)
        closure = f" {first['closure']}" if first["closure"] != BASE_CLOSURE else ""
        out["runs"] = f"{first['config']} {first['model']}{closure}, {first['threads']} threads, seeds 1-{len(group)}"
        spread[key] = out
    return spread


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="CI mode: small matrix, checks only")
    ap.add_argument("--full", action="store_true", help="also the full 3 s bend cases, both models")
    ap.add_argument("--out", default=None, help="results folder (default bench/results/harness[_quick])")
    ap.add_argument("--elbow", default=os.path.join(ROOT, "build", "elbow"))
    ap.add_argument("--bend-duration", type=float, default=None, help="simulated time of the dry bend, s")
    ap.add_argument("--coupled-duration", type=float, default=0.6, help="simulated time of the coupled bend, s")
    ap.add_argument("--seeds", type=int, default=3, help="seeds of the coupled spread runs (default 3)")
    ap.add_argument("--closures", default=BASE_CLOSURE,
                    help="gas turbulence closures, comma-separated, the scenes' first "
                         f"(default {BASE_CLOSURE}; e.g. mixing_length,k_epsilon)")
    ap.add_argument("--keep-runs", action="store_true", help="keep each run's output folder under OUT/runs")
    ap.add_argument("--resume", action="store_true",
                    help="with --keep-runs: take the runs an interrupted harness finished from OUT/runs")
    ap.add_argument("--rounds", type=int, default=None,
                    help="runs of each DEM-only configuration; the fastest counts (default 3, --quick 1)")
    a = ap.parse_args()
    if a.resume and not a.keep_runs:
        ap.error("--resume needs --keep-runs (the runs are kept under OUT/runs)")
    a.closures = [c.strip() for c in a.closures.split(",") if c.strip()]
    bad = [c for c in a.closures if c not in CLOSURES]
    if bad or not a.closures or a.closures[0] != BASE_CLOSURE:
        ap.error(f"--closures: a comma-separated list of {', '.join(CLOSURES)} starting with {BASE_CLOSURE} "
                 f"(the scenes' closure, which the references use); got {','.join(a.closures) or 'nothing'}")
    out = a.out or os.path.join(ROOT, "bench", "results", "harness_quick" if a.quick else "harness")
    os.makedirs(out, exist_ok=True)
    moduli = [1e9, 1e7] if a.quick else [1e9, 1e8, 1e7, 1e6, 1e5]
    a.bend_duration = a.bend_duration or (0.005 if a.quick else 0.05)
    a.seeds = 2 if a.quick else max(2, a.seeds)
    a.coupled_duration = 0.2 if a.quick else a.coupled_duration
    reference_c = 0.4 if a.quick else 0.2
    rounds = a.rounds or (1 if a.quick else 3)

    t_start = time.time()
    print(f"harness: energy test for the allowed time step at G = {', '.join(f'{g:g}' for g in moduli)} Pa",
          flush=True)
    study_dir = tempfile.mkdtemp(prefix="elbow_harness_study_")
    allowed = allowed_fractions(a.elbow, moduli, 50 if a.quick else 500, study_dir)
    shutil.rmtree(study_dir, ignore_errors=True)
    runs = build_runs(a, moduli, allowed, reference_c)
    runs_dir = os.path.join(out, "runs") if a.keep_runs else tempfile.mkdtemp(prefix="elbow_harness_")
    rows = execute(a, runs, runs_dir, rounds)
    if not a.keep_runs:
        shutil.rmtree(runs_dir, ignore_errors=True)
    spread = add_errors(rows)

    flat = [harness_report.flatten(r) for r in rows]
    fields = sorted({k for r in flat for k in r}, key=lambda k: list(flat[0]).index(k) if k in flat[0] else 999)
    with open(os.path.join(out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(flat)
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                            text=True).stdout.strip()
    meta = dict(quick=a.quick, commit=commit, closures=a.closures, cores=os.cpu_count(), rounds=rounds, moduli=moduli,
                allowed_C={f"{g:g}": allowed[g] for g in moduli}, coupled_duration=a.coupled_duration,
                seconds=time.time() - t_start)
    json.dump(dict(meta, rows=rows, seed_spread=spread), open(os.path.join(out, "results.json"), "w"),
              indent=1)
    files = harness_report.write(out, rows, spread, meta)
    print(f"harness: wrote {out}/results.csv, results.json, {', '.join(files)} ({time.time() - t_start:.0f} s)")

    if a.quick:  # end-to-end checks, not timings
        problems = [f"{r['case']} {r['config']} {r['model']} t{r['threads']}: status {r['status']}, exit "
                    f"{r['exit_code']}" for r in rows if r["status"] != "completed" or r["exit_code"] != 0]
        problems += [f"{r['case']} {r['config']} {r['model']}: non-finite {k}" for r in rows
                     for k, v in list(r["figures"].items()) + list(r["errors"].items()) +
                     [("wall_s", r["wall_s"]), ("speedup", r["speedup_vs_reference"])] if not math.isfinite(v)
                     and r["closure"] == BASE_CLOSURE]  # other closures: a short run may see no particle leave
        problems += [f"coupled {r['config']} {r['model']}: no distribution at y/D = {st:g}" for r in rows
                     if r["case"] == COUPLED.name for st in COUPLED.stations
                     if f"{st:g}" not in r["distributions"]]
        problems += [f"missing {f}" for f in ["results.csv", "results.json"] + files
                     if not os.path.exists(os.path.join(out, f)) or not os.path.getsize(os.path.join(out, f))]
        if COUPLED.name not in spread:
            problems.append("no seed spread for the coupled case")
        if problems:
            sys.exit("harness --quick FAILED:\n  " + "\n  ".join(problems))
        print("harness --quick: ok")


if __name__ == "__main__":
    main()
