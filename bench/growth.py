#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Growth study: how the DEM and gas costs scale with problem size.

  DEM: the dense box (`bench_dem --box N`) at N = 1e3, 1e4, 1e5, 1e6 particles, 1 and 2
       threads: ns per particle-step, 2-thread speedup, peak memory, contacts per particle,
       neighbour-list rebuilds, per-system profile. The box side scales with N^(1/3), so
       every size has the same packing and relative fill; the lattice starts compressed
       (contacts from step 0) and settles untimed before the timed steps.
  gas: the H-V bend gas step (`bench_gas --cells-factor F`) at 1x, 2x and 4x the default
       cell count (5 mm cells, 32,844 fluid cells): µs per cell-step at 1 and 2 threads,
       Poisson iterations per step, per-system profile.

Every (size, threads) runs in its own process, so the peak memory (ru_maxrss from
os.wait4) is that of one size. Writes growth.csv, growth.json, report.md, growth_dem.png,
growth_dem_systems.png and growth_gas.png into the results folder, with a progress line and
an ETA. Each run is repeated --rounds times and the fastest counts.

  /usr/bin/python3 bench/growth.py [--quick] [--out DIR] [--rounds N]
                                   [--bench-dem build/bench_dem] [--bench-gas build/bench_gas]

--quick (ctest `bench_growth_quick`): 1e3 and 1e4 particles and gas factor 1, a few steps
each; checks the study end to end (every run finished, every file written, every figure
finite), no timings.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Targets of the benchmark issue (DEM, dense box).
TARGET_NS = 80.0          # ns per particle-step on one core, at 1e5 and 1e6
TARGET_SPEEDUP = 1.7      # 2 threads against 1
TARGET_MEMORY_MIB = 2048  # 1e6 particles
TARGET_SIZES = (100000, 1000000)


def cpu_seconds():
    """(busy, steal) CPU seconds of the whole machine since boot, from /proc/stat."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    hz = os.sysconf("SC_CLK_TCK")
    user, nice, system, _, _, irq, softirq, steal = v[:8]
    return (user + nice + system + irq + softirq) / hz, steal / hz


def run_json(cmd):
    """Runs cmd; returns (exit code, the last JSON line or None, output, peak RSS MiB, cores
    the rest of the machine used meanwhile, cores the hypervisor stole meanwhile)."""
    busy0, steal0 = cpu_seconds()
    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    text = p.stdout.read()
    _, status, usage = os.wait4(p.pid, 0)
    wall = max(time.time() - t0, 1e-9)
    busy1, steal1 = cpu_seconds()
    others = max(0.0, (busy1 - busy0 - usage.ru_utime - usage.ru_stime) / wall)
    steal = (steal1 - steal0) / wall
    p.returncode = os.waitstatus_to_exitcode(status)  # reaped here: Popen must not wait again
    p.stdout.close()
    result = None
    for line in reversed(text.splitlines()):
        if line.startswith("{"):
            try:
                result = json.loads(line)
            except json.JSONDecodeError:
                pass
            break
    return p.returncode, result, text, usage.ru_maxrss / 1024.0, others, steal  # ru_maxrss: KiB


def finite(*values):
    return all(isinstance(v, (int, float)) and math.isfinite(v) for v in values)


def plot_finite(ax, xs, ys, label, style="-", color=None):
    """Plots the finite points (a failed run leaves a nan) on a log x axis."""
    pts = [(x, y) for x, y in zip(xs, ys) if finite(x, y) and x > 0]
    ax.plot([x for x, _ in pts], [y for _, y in pts], "o" + style, label=label, color=color)
    if pts:
        ax.set_xscale("log")


def fmt_num(v, spec):
    return format(v, spec) if finite(v) else "–"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="CI mode: small sizes, checks only")
    ap.add_argument("--out", default=None, help="results folder (default bench/results/growth[_quick])")
    ap.add_argument("--rounds", type=int, default=None,
                    help="runs of each configuration, the fastest counts (default: 3 at 1e3 and 1e4 "
                         "particles, 2 at 1e5 and 1e6 and for the gas; --quick 1)")
    ap.add_argument("--bench-dem", default=os.path.join(ROOT, "build", "bench_dem"))
    ap.add_argument("--bench-gas", default=os.path.join(ROOT, "build", "bench_gas"))
    ap.add_argument("--report-only", action="store_true",
                    help="run nothing: rewrite the report, CSV and figures from OUT/growth.json")
    a = ap.parse_args()
    out = a.out or os.path.join(ROOT, "bench", "results", "growth_quick" if a.quick else "growth")
    os.makedirs(out, exist_ok=True)

    # (particles, timed steps, untimed settling steps, rounds): 5e7-1e8 timed particle-steps
    # per run (10-30 s); the same 100 settling steps (0.5 ms) at every size, past the start's
    # transient (the contacts per particle hold from step 0; at 1e6 each settling step costs
    # a timed one).
    if a.quick:
        dem_sizes = [(1000, 400, 50, 1), (10000, 40, 50, 1)]
        gas_factors = [(1.0, False, 5, 20)]  # (factor, constant CFL, timed steps, warm-up steps)
    else:
        dem_sizes = [(1000, 50000, 100, 3), (10000, 5000, 100, 3), (100000, 1000, 100, 2),
                     (1000000, 100, 100, 2)]
        # dt = 5e-4 s at every size (the scene's step), and at constant CFL (dt ~ cell size,
        # warm-up over the same 0.15 s: 1.5 flow-throughs of the 1.6 m pipe at 16 m/s)
        gas_factors = [(1.0, False, 100, 300), (2.0, False, 60, 300), (4.0, False, 40, 300),
                       (2.0, True, 60, 378), (4.0, True, 40, 476)]
    rounds = {n: a.rounds or r for n, _, _, r in dem_sizes}

    # Rounds go over all sizes in turn (the machine's speed drifts over minutes: each size
    # gets rounds at different times), 1 and 2 threads alternating (a slow spell cannot
    # favour one side).
    runs = []
    for r in range(max(rounds.values())):
        for n, steps, settle, _ in dem_sizes:
            if r >= rounds[n]:
                continue
            for threads in (1, 2):
                runs.append(dict(kind="dem", size=n, threads=threads, round=r, steps=steps, settle=settle,
                                 cmd=[a.bench_dem, "--box", str(n), "--threads", str(threads),
                                      "--steps", str(steps), "--settle", str(settle)],
                                 # ~particle-steps at 1e3, set-up included (out of cache
                                 # from 1e5 on: ~1.6x)
                                 weight=n * (steps + settle + 50) * (1.6 if n >= 100000 else 1.0) + 2e6))
    gas_rounds = a.rounds or (1 if a.quick else 2)
    for f, cfl, steps, warmup in gas_factors:
        for r in range(gas_rounds):
            cells = 32844 * f
            runs.append(dict(kind="gas", size=f, threads=0, variant=cfl, round=r, steps=steps, settle=warmup,
                             cmd=[a.bench_gas, "--cells-factor", f"{f:g}"] + (["--constant-cfl"] if cfl else [])
                             + [str(steps), str(warmup)],
                             # in particle-steps: a cell-step costs ~3 (1 thread), ~2 (2 threads)
                             weight=cells * (2 * warmup + 5 * steps) + 2e6))

    load_before = os.getloadavg()
    t_start = time.time()
    total_weight = sum(r["weight"] for r in runs)
    done_weight = 0.0
    problems = []
    earlier = None
    if a.report_only:  # the runs of an earlier study, with the same configuration
        earlier = json.load(open(os.path.join(out, "growth.json")))
        runs = earlier["runs"]
    for k, r in enumerate([] if a.report_only else runs):
        elapsed = time.time() - t_start
        eta = f", ETA {elapsed / done_weight * (total_weight - done_weight):.0f} s" if done_weight else ""
        what = (f"dense box {r['size']:,} particles, {r['threads']} thread(s), {r['steps']} steps"
                if r["kind"] == "dem" else f"gas x{r['size']:g} cells{', constant CFL' if r['variant'] else ''}, "
                f"1 and 2 threads, {r['steps']} steps")
        print(f"[{k + 1}/{len(runs)}] {what}, round {r['round'] + 1}{eta}", flush=True)
        t0 = time.time()
        rc, res, text, rss, others, steal = run_json(r["cmd"])
        r.update(exit_code=rc, result=res, peak_mib=rss, wall_s=time.time() - t0, other_cores=others,
                 steal_cores=steal)
        busy = f"others {others:.2f} cores, steal {steal:.2f}"
        done_weight += r["weight"]
        if rc != 0 or res is None:
            tail = text.strip().splitlines()[-1] if text.strip() else ""
            problems.append(f"{' '.join(r['cmd'])}: exit {rc}, {'no JSON line' if res is None else ''} {tail}")
            print(f"  FAILED (exit {rc}): {tail}", flush=True)
        elif r["kind"] == "dem":
            print(f"  {res['ns_per_particle_step']:.1f} ns/particle-step, {res['contacts_per_particle']:.2f} "
                  f"contacts/particle, {res['neighbour_rebuilds']} rebuilds, {res['cores_used']:.2f} cores, "
                  f"peak {rss:.0f} MiB ({r['wall_s']:.1f} s; {busy})", flush=True)
        else:
            print(f"  {res['fluid_cells']:,} cells: {res['us_per_cell_step_1']:.3f} / {res['us_per_cell_step_2']:.3f} "
                  f"µs/cell-step (1 / 2 threads, {res['threads_1']['cores_used']:.2f} / "
                  f"{res['threads_2']['cores_used']:.2f} cores), {res['poisson_iterations_per_step']:.2f} "
                  f"Poisson it/step, peak {rss:.0f} MiB ({r['wall_s']:.1f} s; {busy})", flush=True)
    study_s = time.time() - t_start
    load_after = os.getloadavg()
    if earlier:
        study_s, load_before, load_after = earlier["study_seconds"], earlier["load_before"], earlier["load_after"]

    # Best round of each configuration; peak memory: the largest of its rounds.
    def best(kind, size, threads, variant=None):
        ok = [r for r in runs if r["kind"] == kind and r["size"] == size and r["threads"] == threads
              and r.get("variant") == variant and r["result"] is not None and r["exit_code"] == 0]
        if not ok:
            return None, float("nan")
        key = (lambda r: r["result"]["seconds"]) if kind == "dem" else (lambda r: r["result"]["threads_1"]["seconds"])
        return min(ok, key=key)["result"], max(r["peak_mib"] for r in ok)

    def spread(kind, size, threads, value, variant=None):
        """min-max of a figure over the rounds, as text ('' with one round)."""
        v = [value(r["result"]) for r in runs if r["kind"] == kind and r["size"] == size and r["threads"] == threads
             and r.get("variant") == variant and r["result"] is not None and r["exit_code"] == 0]
        return f" ({min(v):.3g}–{max(v):.3g})" if len(v) > 1 else ""

    nan = float("nan")
    dem_rows = []
    for n, steps, settle, _ in dem_sizes:
        one, mem1 = best("dem", n, 1)
        two, mem2 = best("dem", n, 2)
        row = dict(kind="dem", size=n, steps=steps, settle_steps=settle, rounds=rounds[n])
        for t, res, mem in ((1, one, mem1), (2, two, mem2)):
            res = res or {}
            row[f"ns_per_particle_step_{t}"] = res.get("ns_per_particle_step", nan)
            row[f"seconds_{t}"] = res.get("seconds", nan)
            row[f"peak_mib_{t}"] = mem
            row[f"rebuilds_{t}"] = res.get("neighbour_rebuilds", nan)
            row[f"cores_used_{t}"] = res.get("cores_used", nan)
            row[f"ns_range_{t}"] = spread("dem", n, t, lambda x: x["ns_per_particle_step"])
        res = one or {}
        row.update(speedup_2_threads=row["seconds_1"] / row["seconds_2"],
                   pair_contacts_per_particle=res.get("pair_contacts_per_particle", nan),
                   wall_contacts_per_particle=res.get("wall_contacts_per_particle", nan),
                   contacts_per_particle=res.get("contacts_per_particle", nan),
                   contacts_per_particle_start=res.get("pair_contacts_per_particle_start", nan)
                   + res.get("wall_contacts_per_particle_start", nan),
                   neighbour_pairs_per_particle=res.get("neighbour_pairs", nan) / n,
                   mean_speed_m_s=res.get("mean_speed_m_s", nan),
                   rebuild_ns_per_particle=res.get("rebuild_ns_per_particle", nan),
                   peak_mib_timed_1=res.get("max_rss_mib_timed", nan),
                   side_m=res.get("side_m", nan),
                   top_systems_1="; ".join(f"{e['system']} {100 * e['share']:.0f}%"
                                           for e in res.get("profile", [])[:4]))
        dem_rows.append(row)
    gas_rows = []
    for f, cfl, steps, warmup in gas_factors:
        res, mem = best("gas", f, 0, cfl)
        res = res or {}
        t1 = res.get("threads_1", {})
        gas_rows.append(dict(kind="gas", size=f, constant_cfl=cfl, steps=steps, settle_steps=warmup,
                             rounds=gas_rounds, dt_s=res.get("dt_s", nan),
                             fluid_cells=res.get("fluid_cells", nan), cell_size_m=res.get("cell_size_m", nan),
                             us_per_cell_step_1=res.get("us_per_cell_step_1", nan),
                             us_per_cell_step_2=res.get("us_per_cell_step_2", nan),
                             speedup_2_threads=res.get("speedup_2_threads", nan),
                             poisson_iterations_per_step=res.get("poisson_iterations_per_step", nan),
                             convective_passes_per_step=t1.get("convective_passes_per_step", nan),
                             diffusive_substeps_per_step=t1.get("diffusive_substeps_per_step", nan),
                             warmup_poisson_iterations_per_step=res.get("warmup_poisson_iterations_per_step", nan),
                             max_cfl=t1.get("max_cfl", nan), peak_mib=mem,
                             cores_used_1=t1.get("cores_used", nan),
                             cores_used_2=res.get("threads_2", {}).get("cores_used", nan),
                             us_range_1=spread("gas", f, 0, lambda x: x["us_per_cell_step_1"], cfl),
                             us_range_2=spread("gas", f, 0, lambda x: x["us_per_cell_step_2"], cfl),
                             bitwise_identical=res.get("bitwise_identical", False),
                             top_systems_1="; ".join(f"{e['system']} {100 * e['share']:.0f}%"
                                                     for e in t1.get("profile", [])[:4])))

    # Targets (full study): one core, two threads, memory.
    targets = []
    if not a.quick:
        for row in dem_rows:
            if row["size"] in TARGET_SIZES:
                targets.append((f"≤ {TARGET_NS:g} ns per particle-step at {row['size']:,}, 1 thread",
                                f"{row['ns_per_particle_step_1']:.1f}", row["ns_per_particle_step_1"] <= TARGET_NS))
                targets.append((f"≥ {TARGET_SPEEDUP:g}x on 2 threads at {row['size']:,}",
                                f"{row['speedup_2_threads']:.2f}x", row["speedup_2_threads"] >= TARGET_SPEEDUP))
            if row["size"] == 1000000:
                mem = max(row["peak_mib_1"], row["peak_mib_2"])
                targets.append((f"1e6 particles in < 2 GiB", f"{mem:.0f} MiB", mem < TARGET_MEMORY_MIB))

    # --- files ---
    fields = sorted({k for row in dem_rows + gas_rows for k in row},
                    key=lambda k: (k not in ("kind", "size"), k))
    with open(os.path.join(out, "growth.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(dem_rows + gas_rows)
    commit = earlier["commit"] if earlier else subprocess.run(
        ["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE, text=True).stdout.strip()
    json.dump(dict(quick=a.quick, commit=commit, cores=os.cpu_count(), study_seconds=study_s,
                   load_before=load_before, load_after=load_after, dem=dem_rows, gas=gas_rows,
                   targets=[dict(target=t, value=v, met=m) for t, v, m in targets],
                   runs=[{k: v for k, v in r.items() if k != "weight"} for r in runs]),
              open(os.path.join(out, "growth.json"), "w"), indent=1)

    profiles = {}  # (size) -> {system: ns per particle-step}, 1 thread, best round
    for n, _, _, _ in dem_sizes:
        res, _ = best("dem", n, 1)
        profiles[n] = {e["system"]: e["ns_per_particle_step"] for e in (res or {}).get("profile", [])}
    systems = sorted({s for p in profiles.values() for s in p},
                     key=lambda s: -max(p.get(s, 0.0) for p in profiles.values()))

    others = [r["other_cores"] for r in runs] or [nan]
    steals = [r["steal_cores"] for r in runs] or [nan]
    any_dem = next((r["result"] for r in runs if r["kind"] == "dem" and r["result"]), {})
    lattice = (any_dem.get("lattice_spacing_radii", nan), any_dem.get("lattice_jitter_radii", nan))
    md = ["# Growth study: cost against problem size", "",
          f"`/usr/bin/python3 bench/growth.py{' --quick' if a.quick else ''}` at commit {commit} on "
          f"{os.cpu_count()} cores, {study_s:.0f} s. Load average before {load_before[0]:.2f}, after "
          f"{load_after[0]:.2f} (1 min). The machine is shared: during each run the other processes "
          f"used {min(others):.2f}–{max(others):.2f} cores (mean {sum(others) / len(others):.2f}) and "
          f"the hypervisor stole {min(steals):.2f}–{max(steals):.2f} (/proc/stat; per run in growth.json). "
          "Each (size, "
          "threads) is its own process; peak memory is its ru_maxrss. Best of the rounds shown; 1- and "
          "2-thread runs alternate; the rounds go over all sizes in turn; in brackets the range over "
          "the rounds (this machine's speed drifts by up to ~40 % over minutes, bench/README.md).", "",
          "## DEM: dense box", "",
          "`bench_dem --box N --threads T --steps S --settle S0`: N particles of radius 1.5 mm "
          "(G = 1e7 Pa, dt = 5e-6 s) in a closed box about 0.1 m (N / 20,000)^(1/3) wide (rows of "
          "the lattice span it wall to wall), lid at twice the side, from a compressed jittered cubic "
          f"lattice (spacing {lattice[0]:g} R, jitter ±{lattice[1]:g} R: every axis neighbour and the "
          "side walls overlap at step 0, about as much as the weight of the column presses them), S0 "
          "untimed settling steps, then S timed steps. Contacts per particle: touching pair partners "
          "(a pair counts at both of its particles) plus touching walls, at the end of the timed "
          "steps; listed pairs: the neighbour list. Rebuilds: of the neighbour list in the timed "
          "steps; after them one rebuild is forced (untimed) so that the peak memory includes one "
          "(a rebuild copies the contact history), its cost in the rebuild column. Cores used: "
          "process CPU time / wall time of the timed steps (below 2 on 2 threads: the machine's "
          "other load took a core). The 1- and 2-thread results are the same simulation (the "
          "engine is bitwise independent of the thread count).", "",
          "| particles | side [m] | steps (settle) | rounds | ns/particle-step 1 thread | 2 threads | "
          "2-thread speedup | cores used 1 / 2 threads | peak MiB 1 / 2 threads | contacts/particle "
          "(pair + wall) | listed pairs/particle | rebuilds 1 / 2 | rebuild [µs/particle] | "
          "mean speed [m/s] |",
          "|" + "---|" * 14]
    for r in dem_rows:
        md.append(f"| {r['size']:,} | {fmt_num(r['side_m'], '.3f')} | {r['steps']} ({r['settle_steps']}) | "
                  f"{r['rounds']} | {fmt_num(r['ns_per_particle_step_1'], '.1f')}{r['ns_range_1']} | "
                  f"{fmt_num(r['ns_per_particle_step_2'], '.1f')}{r['ns_range_2']} | "
                  f"{fmt_num(r['speedup_2_threads'], '.2f')}x | "
                  f"{fmt_num(r['cores_used_1'], '.2f')} / {fmt_num(r['cores_used_2'], '.2f')} | "
                  f"{fmt_num(r['peak_mib_1'], '.0f')} / {fmt_num(r['peak_mib_2'], '.0f')} | "
                  f"{fmt_num(r['contacts_per_particle'], '.2f')} ({fmt_num(r['pair_contacts_per_particle'], '.2f')}"
                  f" + {fmt_num(r['wall_contacts_per_particle'], '.3f')}) | "
                  f"{fmt_num(r['neighbour_pairs_per_particle'], '.2f')} | {r['rebuilds_1']} / {r['rebuilds_2']} | "
                  f"{fmt_num(r['rebuild_ns_per_particle'] / 1e3, '.2f')} | {fmt_num(r['mean_speed_m_s'], '.2g')} |")
    md += ["", "Particle loops over fewer than 8,192 particles run serially (`dem.serial_below`, "
           "bench/README.md): at 1,000 particles the 2-thread run does the same serial work, so its "
           "speedup is ~1 by design."]
    if targets:
        md += ["", "| target | measured | met |", "|---|---|---|"]
        md += [f"| {t} | {v} | {'yes' if m else '**no**'} |" for t, v, m in targets]
    md += ["", "Per-system cost, 1 thread, ns per particle-step (share of the timed wall time):", "",
           "| system | " + " | ".join(f"{n:,}" for n, _, _, _ in dem_sizes) + " |",
           "|---|" + "---|" * len(dem_sizes)]
    for s in systems:
        cells = []
        for n, _, _, _ in dem_sizes:
            res, _ = best("dem", n, 1)
            e = next((e for e in (res or {}).get("profile", []) if e["system"] == s), None)
            cells.append(f"{e['ns_per_particle_step']:.1f} ({100 * e['share']:.0f} %)" if e else "–")
        md.append(f"| {s} | " + " | ".join(cells) + " |")
    # Where the growth comes from: each system's change from the smallest to the largest size.
    first, last = dem_rows[0], dem_rows[-1]
    p0, p1 = profiles[first["size"]], profiles[last["size"]]
    if p0 and p1 and finite(first["ns_per_particle_step_1"], last["ns_per_particle_step_1"]):
        deltas = sorted(((s, p0.get(s, 0.0), p1.get(s, 0.0)) for s in systems), key=lambda t: -abs(t[2] - t[1]))
        md += ["", f"Growth, 1 thread: {first['size']:,} → {last['size']:,} particles, "
               f"{first['ns_per_particle_step_1']:.1f} → {last['ns_per_particle_step_1']:.1f} ns per particle-step "
               f"(×{last['ns_per_particle_step_1'] / first['ns_per_particle_step_1']:.2f}); by system: "
               + ", ".join(f"{s} {a:.1f} → {b:.1f} ({b - a:+.1f})" for s, a, b in deltas if abs(b - a) >= 0.5)
               + ". pair_contact per touching pair partner (ns per particle-step / pair contacts per "
               "particle): " + ", ".join(
                   f"{r['size']:,}: {profiles[r['size']].get('pair_contact', nan) / r['pair_contacts_per_particle']:.1f} ns"
                   for r in dem_rows if r["pair_contacts_per_particle"] > 0) + "."]
    md += ["", "![DEM cost against size](growth_dem.png)", "",
           "![DEM per-system cost against size](growth_dem_systems.png)", "",
           "## Gas: H-V bend", "",
           "`bench_gas --cells-factor F [--constant-cfl] steps warm-up`: the default H-V bend grid with "
           "the cell size scaled by F^(-1/3) (5 mm at F = 1), 16 m/s. dt = 5e-4 s at every size (the "
           "scene's step: the convective CFL grows with F^(1/3) and the explicit diffusion limit with "
           "F^(2/3), so the sub-steps per step grow), or at constant CFL (dt scaled with the cell, "
           "warm-up over the same simulated time). Warm-up at 2 threads, then the timed steps at 1 "
           "and 2 threads from the same state (bitwise identical). Peak memory includes one copy of "
           "the gas state (both thread counts start from it).", "",
           "| factor | dt [s] | fluid cells | cell [mm] | steps (warm-up) | µs/cell-step 1 thread | 2 threads | "
           "2-thread speedup | cores used 1 / 2 | Poisson it/step (warm-up) | convective sweeps/step | "
           "diffusive sub-steps/step | max CFL | peak MiB |",
           "|" + "---|" * 14]
    for r in gas_rows:
        md.append(f"| {r['size']:g} | {fmt_num(r['dt_s'], '.3g')}{' (constant CFL)' if r['constant_cfl'] else ''} | "
                  f"{fmt_num(r['fluid_cells'], ',')} | {fmt_num(1e3 * r['cell_size_m'], '.2f')} | "
                  f"{r['steps']} ({r['settle_steps']}) | {fmt_num(r['us_per_cell_step_1'], '.3f')}{r['us_range_1']} | "
                  f"{fmt_num(r['us_per_cell_step_2'], '.3f')}{r['us_range_2']} | "
                  f"{fmt_num(r['speedup_2_threads'], '.2f')}x | "
                  f"{fmt_num(r['cores_used_1'], '.2f')} / {fmt_num(r['cores_used_2'], '.2f')} | "
                  f"{fmt_num(r['poisson_iterations_per_step'], '.2f')} "
                  f"({fmt_num(r['warmup_poisson_iterations_per_step'], '.2f')}) | "
                  f"{fmt_num(r['convective_passes_per_step'], '.1f')} | "
                  f"{fmt_num(r['diffusive_substeps_per_step'], '.1f')} | {fmt_num(r['max_cfl'], '.2f')} | "
                  f"{fmt_num(r['peak_mib'], '.0f')} |")
    gas_profiles = []
    for f, cfl, _, _ in gas_factors:
        res, _ = best("gas", f, 0, cfl)
        gas_profiles.append({e["system"]: e for e in (res or {}).get("threads_1", {}).get("profile", [])})
    gas_systems = sorted({s for p in gas_profiles for s in p},
                         key=lambda s: -max(p[s]["us_per_cell_step"] if s in p else 0.0 for p in gas_profiles))
    md += ["", "Per-system cost, 1 thread, µs per cell-step (share of the timed wall time):", "",
           "| system | " + " | ".join(f"x{f:g}{' CFL' if cfl else ''}" for f, cfl, _, _ in gas_factors) + " |",
           "|---|" + "---|" * len(gas_factors)]
    for s in gas_systems:
        md.append(f"| {s} | " + " | ".join(f"{p[s]['us_per_cell_step']:.3f} ({100 * p[s]['share']:.0f} %)"
                                          if s in p else "–" for p in gas_profiles) + " |")
    # The gas step's work per cell grows with the sub-steps and Poisson iterations a step
    # needs; per unit of that work the cost should stay flat.
    md += ["", "Per unit of work, 1 thread, µs per cell: gas_diffusion_sources per diffusive sub-step, "
           "gas_convection per 1D sweep, gas_pressure_solve per Poisson iteration:", "",
           "| factor | diffusion / sub-step | convection / sweep | pressure / iteration |", "|---|---|---|---|"]
    for (f, cfl, _, _), r, prof in zip(gas_factors, gas_rows, gas_profiles):
        def per(system, count):
            e = prof.get(system)
            return f"{e['us_per_cell_step'] / count:.4f}" if e and finite(count) and count > 0 else "–"
        md.append(f"| x{f:g}{' CFL' if cfl else ''} | {per('gas_diffusion_sources', r['diffusive_substeps_per_step'])} | "
                  f"{per('gas_convection', r['convective_passes_per_step'])} | "
                  f"{per('gas_pressure_solve', r['poisson_iterations_per_step'])} |")
    md += ["", "![gas cost against size](growth_gas.png)", ""]
    open(os.path.join(out, "report.md"), "w").write("\n".join(md))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    xs = [r["size"] for r in dem_rows]
    for t in (1, 2):
        plot_finite(ax, xs, [r[f"ns_per_particle_step_{t}"] for r in dem_rows], f"{t} thread{'s' if t > 1 else ''}")
    ax.axhline(TARGET_NS, color="C3", ls="--", lw=1, label=f"target {TARGET_NS:g} ns (1 thread)")
    ax.set_ylim(bottom=0)
    ax.set_xlabel("particles")
    ax.set_ylabel("ns per particle-step")
    ax.set_title("DEM dense box")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "growth_dem.png"), dpi=110)
    fig, ax = plt.subplots(figsize=(6.5, 4.0))
    bottom = [0.0] * len(xs)
    for s in systems:
        h = [profiles[n].get(s, 0.0) for n in xs]
        ax.bar(range(len(xs)), h, bottom=bottom, label=s)
        bottom = [b + v for b, v in zip(bottom, h)]
    ax.set_xticks(range(len(xs)), [f"{n:,}" for n in xs])
    ax.set_xlabel("particles")
    ax.set_ylabel("ns per particle-step, 1 thread")
    ax.set_title("DEM dense box: per-system cost")
    ax.legend(fontsize=6, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "growth_dem_systems.png"), dpi=110)
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for cfl in (False, True):
        rows = [r for r in gas_rows if r["constant_cfl"] == cfl or r["size"] == 1.0]  # x1: the same run
        if not any(r["constant_cfl"] == cfl for r in rows):
            continue
        for t in (1, 2):
            plot_finite(ax, [r["fluid_cells"] for r in rows], [r[f"us_per_cell_step_{t}"] for r in rows],
                        f"{t} thread{'s' if t > 1 else ''}{', constant CFL' if cfl else ', dt 5e-4 s'}",
                        style=("--" if cfl else "-"), color=f"C{t - 1}")
    for r in gas_rows:  # what a step costs: Poisson iterations, diffusive sub-steps
        if finite(r["fluid_cells"], r["us_per_cell_step_1"], r["poisson_iterations_per_step"]):
            ax.annotate(f"{r['poisson_iterations_per_step']:.1f} it, {r['diffusive_substeps_per_step']:.0f} diff",
                        (r["fluid_cells"], r["us_per_cell_step_1"]), fontsize=6, xytext=(3, 3),
                        textcoords="offset points")
    ax.set_ylim(bottom=0)
    ax.set_xlabel("fluid cells")
    ax.set_ylabel("µs per cell-step")
    ax.set_title("gas step, H-V bend")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "growth_gas.png"), dpi=110)
    files = ("growth.csv", "growth.json", "report.md", "growth_dem.png", "growth_dem_systems.png", "growth_gas.png")
    print(f"growth: wrote {', '.join(files)} into {out} ({time.time() - t_start:.0f} s)")

    if a.quick:  # end-to-end checks, not timings
        problems += [f"missing {f}" for f in files
                     if not os.path.exists(os.path.join(out, f)) or not os.path.getsize(os.path.join(out, f))]
        for r in dem_rows:
            if not finite(r["ns_per_particle_step_1"], r["ns_per_particle_step_2"], r["speedup_2_threads"],
                          r["peak_mib_1"], r["contacts_per_particle"]) or r["contacts_per_particle"] <= 0:
                problems.append(f"dem {r['size']}: non-finite figure or no contacts")
        for r in gas_rows:
            if not finite(r["us_per_cell_step_1"], r["us_per_cell_step_2"], r["poisson_iterations_per_step"],
                          r["peak_mib"]) or not r["bitwise_identical"]:
                problems.append(f"gas x{r['size']:g}: non-finite figure or 1/2 threads not bitwise identical")
        if problems:
            sys.exit("growth --quick FAILED:\n  " + "\n  ".join(problems))
        print("growth --quick: ok")
    elif problems:
        sys.exit("growth: some runs failed:\n  " + "\n  ".join(problems))


if __name__ == "__main__":
    main()
