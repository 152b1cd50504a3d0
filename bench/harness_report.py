# SPDX-License-Identifier: MIT
"""The harness's report: the shortcut table (speedup of each shortcut alone and combined
against the ideal, the error it costs beside the seed spread), where the time goes (per-system
costs in groups), every run, and the plots (error against run time with the Pareto front,
stacked per-system costs, speedup bars)."""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GROUPS = ["DEM contacts", "DEM, other", "coupling, per DEM step", "coupling, per gas step", "gas step"]
DEM_GROUPS = GROUPS[:3]  # what runs every DEM (sub-)step: the "DEM speedup"


def group_of(system):
    if system.startswith("gas_"):
        return "gas step"
    if system in ("coupling_close_interval", "coupling_freeze_gas_field"):
        return "coupling, per gas step"
    if system in ("coupling_refresh", "fluid_force", "coupling_pay_leaving"):
        return "coupling, per DEM step"
    if system in ("wall_contact", "pair_contact", "broadphase"):
        return "DEM contacts"
    return "DEM, other"


def grouped(row):
    out = {g: 0.0 for g in GROUPS}
    for system, seconds in row["profile"].items():
        out[group_of(system)] += seconds
    return out


def dem_seconds(row):
    g = grouped(row)
    return sum(g[k] for k in DEM_GROUPS)


def flatten(row):
    """One CSV line: scalars, figures and errors as columns; no profile or distributions."""
    out = {k: v for k, v in row.items() if k not in ("figures", "errors", "distributions", "profile")}
    out.update({f"fig_{k}": v for k, v in row["figures"].items()})
    out.update({f"err_{k}": v for k, v in row.get("errors", {}).items()})
    out.update({f"sec_{k.replace(' ', '_').replace(',', '')}": v for k, v in grouped(row).items()})
    return out


def find(rows, case, config, model="", threads=2, closure="mixing_length"):
    return next((r for r in rows if r["case"] == case and r["config"] == config and r["model"] == model
                 and r["threads"] == threads and r["seed"] == 1 and r.get("closure", "mixing_length") == closure),
                None)


def shortcut_pairs(rows):
    """(shortcut, case, slow row, fast row, ideal) for each shortcut alone and combined."""
    out = []
    for threads in (2, 1):
        for case, model in (("hv_bend_dry", ""), ("hv_bend_coupled", "traditional")):
            for a_cfg, b_cfg, what in (("G=1e+09", "G=1e+07", "stiffness 1e9 → 1e7, allowed Δt"),
                                       ("paper G=1e+09", "paper G=1e+07", "stiffness 1e9 → 1e7, paper's Δt")):
                a, b = find(rows, case, a_cfg, model, threads), find(rows, case, b_cfg, model, threads)
                if a and b:
                    out.append((what, case, a, b, b["dt_s"] / a["dt_s"]))
        case = "hv_bend_coupled"
        for cfg in ("paper G=1e+07", "G=1e+07", "G=1e+09"):
            a, b = find(rows, case, cfg, "traditional", threads), find(rows, case, cfg, "simplified", threads)
            if a and b:
                out.append((f"model: traditional → simplified ({cfg.replace('+0', '')})", case, a, b, 1.0))
        for full in ("hv_bend_full", "vh_bend_full", "hh_bend_full"):  # --full: the 3 s cases
            a, b = find(rows, full, "paper G=1e+07", "traditional", threads), find(
                rows, full, "paper G=1e+07", "simplified", threads)
            if a and b:
                out.append(("model: traditional → simplified (3 s)", full, a, b, 1.0))
        for closure in sorted({r.get("closure", "mixing_length") for r in rows} - {"mixing_length"}):
            for c in ["hv_bend_coupled", "hv_bend_full", "vh_bend_full", "hh_bend_full"]:
                for model in ("traditional", "simplified"):
                    a = find(rows, c, "paper G=1e+07", model, threads)
                    b = find(rows, c, "paper G=1e+07", model, threads, closure)
                    if a and b:
                        out.append((f"closure: mixing_length → {closure} ({model})", c, a, b, 1.0))
        for a_cfg, b_cfg, what in (("paper G=1e+09", "paper G=1e+07", "combined, paper's Δt"),
                                   ("G=1e+09", "G=1e+07", "combined, allowed Δt")):
            a, b = find(rows, case, a_cfg, "traditional", threads), find(rows, case, b_cfg, "simplified", threads)
            if a and b:
                out.append((what, case, a, b, b["dt_s"] / a["dt_s"]))
    return out


def fmt(v, digits=3):
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:.{digits}g}"
    return str(v)


def error_keys(rows, case):
    keys = []
    for r in rows:
        if r["case"] == case:
            keys += [k for k in r["errors"] if k not in keys]
    return keys


def write(out, rows, spread, meta):
    files = ["report.md", "error_vs_time.png", "speedup.png", "system_costs.png"]
    pairs = shortcut_pairs(rows)
    md = ["# Benchmark harness: stiffness reduction and model simplification", "",
          f"`/usr/bin/python3 bench/harness.py{' --quick' if meta['quick'] else ''}` at commit {meta['commit']} "
          f"on {meta['cores']} cores: {len(rows)} runs, {meta['seconds']:.0f} s. DEM-only runs are the best of "
          f"{meta['rounds']} round(s); coupled runs ran once. Allowed C per G (energy test, error < 0.05 %): "
          + ", ".join(f"{g} Pa: {c if c else 'passes through (0.9 used)'}" for g, c in meta["allowed_C"].items())
          + f". The coupled case is scenes/hv_bend.toml shortened to {meta['coupled_duration']:g} s with the "
          "probes over its second half; its DEM step is rounded down so that gas.dt is a whole number of "
          "sub-steps with a refresh every 20-25 of them.", "",
          "## Speedup of each shortcut, and what it costs", "",
          "Speedup: the slow configuration's wall time over the fast one's. DEM speedup: the same for the "
          "time of the systems that run every DEM step (contacts, integration, the coupling's per-step "
          "work); ideal: the Δt ratio. Errors: the fast configuration against the reference run; the seed "
          "spread (last lines) is the same figure between runs that differ only in the seed.", ""]
    ekeys = error_keys(rows, "hv_bend_coupled")
    md += ["| shortcut | case | threads | slow [s] | fast [s] | speedup | DEM speedup | ideal | DEM / ideal | "
           + " | ".join(ekeys) + " |", "|" + "---|" * (9 + len(ekeys))]
    for what, case, a, b, ideal in pairs:
        dem = dem_seconds(a) / dem_seconds(b) if dem_seconds(b) > 0 else math.nan
        errs = " | ".join(fmt(b["errors"].get(k, math.nan)) for k in ekeys)
        md.append(f"| {what} | {case} | {a['threads']} | {fmt(a['wall_s'])} | {fmt(b['wall_s'])} | "
                  f"{fmt(a['wall_s'] / b['wall_s'])} | {fmt(dem)} | {fmt(ideal)} | "
                  f"{fmt(100 * dem / ideal, 3)} % | {errs} |")
    for case, s in spread.items():
        md.append(f"| seed spread ({s['runs']}) | {case} | | | | | | | | "
                  + " | ".join(fmt(s.get(k, math.nan)) for k in ekeys) + " |")
    md += ["", "## Where the time goes", "",
           "Per-system seconds from the built-in profiler, in groups. At 2 threads with `coupling.overlap` "
           "the gas step runs beside the DEM sub-steps, so the groups add up to more than the wall time.", "",
           "| shortcut | case | threads | run | wall [s] | " + " | ".join(GROUPS) + " |",
           "|" + "---|" * (5 + len(GROUPS))]
    for what, case, a, b, _ in pairs:
        for label, r in (("slow", a), ("fast", b)):
            g = grouped(r)
            md.append(f"| {what} | {case} | {r['threads']} | {label}: {r['config']} {r['model']} | "
                      f"{fmt(r['wall_s'])} | " + " | ".join(fmt(g[k]) for k in GROUPS) + " |")
    md += ["", "Where each shortcut's saving comes from (share of the system seconds saved, per group; a "
           "negative share is a group that got dearer):", ""]
    for what, case, a, b, _ in pairs:
        ga, gb = grouped(a), grouped(b)
        saved = sum(ga.values()) - sum(gb.values())
        if saved <= 0:
            md.append(f"- {what}, {case}, {a['threads']} thread(s): no system time saved")
            continue
        parts = ", ".join(f"{k} {100 * (ga[k] - gb[k]) / saved:.0f} %" for k in GROUPS if ga[k] or gb[k])
        md.append(f"- {what}, {case}, {a['threads']} thread(s): {saved:.3g} s saved: {parts}")
    md += ["", "## Every run", "",
           "Errors against the reference run of the same case (first row of each case); nan: no figure "
           "(a particle passed through a wall, or no particle reached the probe). Load before: the 1-minute "
           "load average when the run started (above ~0.5: another process held a core, and the wall time "
           "is inflated).", ""]
    for case in dict.fromkeys(r["case"] for r in rows):
        ek = error_keys(rows, case)
        md += [f"### {case}", "",
               "| config | model | closure | G [Pa] | C | Δt [s] | threads | seed | load before | wall [s] | "
               "DEM steps | gas steps | escapes | max overlap/R | " + " | ".join(ek) + " | speedup | ideal |",
               "|" + "---|" * (16 + len(ek))]
        for r in (x for x in rows if x["case"] == case):
            md.append(f"| {r['config']} | {r['model']} | {r.get('closure', 'mixing_length')} | {r['G_Pa']:g} | {fmt(r['C'])} | {fmt(r['dt_s'])} | "
                      f"{r['threads']} | {r['seed']} | {fmt(r.get('load_before', math.nan), 2)} | {fmt(r['wall_s'])} | "
                      f"{r['dem_steps']} | {r['gas_steps']} | "
                      f"{r['escapes']} | {fmt(r['max_overlap_ratio'])} | "
                      + " | ".join(fmt(r["errors"].get(k, math.nan)) for k in ek)
                      + f" | {fmt(r['speedup_vs_reference'])} | {fmt(r['ideal_speedup'])} |")
        md.append("")
    md += ["![error against run time](error_vs_time.png)", "", "![speedup](speedup.png)", "",
           "![per-system cost](system_costs.png)", ""]
    open(os.path.join(out, "report.md"), "w").write("\n".join(md))
    plot_error_vs_time(out, rows, spread)
    plot_speedup(out, pairs)
    plot_system_costs(out, rows)
    return files


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)
    plt.close(fig)


def panels(rows):
    """(case, error key, label) of each error-against-time panel."""
    out = []
    for case in dict.fromkeys(r["case"] for r in rows):
        if case == "hv_bend_coupled":
            keys = [k for k in error_keys(rows, case) if k.startswith("L1_")][:1] + ["residence_time_s"]
            out += [(case, k, f"{case}: |{k}|") for k in keys]
        elif not case.endswith("_full"):
            out.append((case, error_keys(rows, case)[0], f"{case}"))
    return out


def plot_error_vs_time(out, rows, spread):
    ps = panels(rows)
    fig, axes = plt.subplots(1, len(ps), figsize=(4.2 * len(ps), 3.8), squeeze=False)
    for ax, (case, key, title) in zip(axes[0], ps):
        threads = 2 if case == "hv_bend_coupled" else 1
        pts = [r for r in rows if r["case"] == case and r["seed"] == 1 and
               (r["threads"] == threads or r["config"] == "reference")]
        for model, marker in (("", "o"), ("traditional", "o"), ("simplified", "s")):
            sel = [r for r in pts if r["model"] == model]
            if sel:
                ax.scatter([r["wall_s"] for r in sel], [abs(r["errors"].get(key, math.nan)) for r in sel],
                           marker=marker, label=model or None)
        for r in pts:
            label = r["config"].replace("+0", "")
            if r.get("closure", "mixing_length") != "mixing_length":
                label += " " + r["closure"]
            at = (r["wall_s"], abs(r["errors"].get(key, math.nan)))
            if all(math.isfinite(v) for v in at):
                ax.annotate(label, at, fontsize=6)
        # Pareto front: the configurations no other beats in both run time and error.
        front = sorted((r["wall_s"], abs(r["errors"].get(key, math.nan))) for r in pts
                       if math.isfinite(r["errors"].get(key, math.nan)) and math.isfinite(r["wall_s"]))
        best, line = float("inf"), []
        for t, e in front:
            if e < best:
                best = e
                line.append((t, e))
        if line:
            ax.step([t for t, _ in line], [e for _, e in line], where="post", color="C3", label="Pareto front")
        if case in spread and math.isfinite(spread[case].get(key, math.nan)):
            ax.axhline(spread[case][key], color="grey", ls="--", label="seed spread")
        if line:
            ax.set_xscale("log")
        else:  # no run has a finite error (e.g. no particle reached the probe in a short run)
            ax.text(0.5, 0.5, f"no finite {key}", ha="center", va="center", transform=ax.transAxes)
        ax.set_xlabel(f"wall time [s], {threads} thread(s)")
        ax.set_ylabel("|error against the reference|")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=6)
    save(fig, out, "error_vs_time.png")


def plot_speedup(out, pairs):
    sel = [p for p in pairs if p[2]["threads"] == 2] or pairs
    fig, ax = plt.subplots(figsize=(max(6, 1.1 * len(sel)), 4))
    x = range(len(sel))
    ax.bar([i - 0.27 for i in x], [a["wall_s"] / b["wall_s"] for _, _, a, b, _ in sel], 0.27, label="wall time")
    ax.bar([i for i in x], [dem_seconds(a) / max(dem_seconds(b), 1e-300) for _, _, a, b, _ in sel], 0.27,
           label="DEM systems")
    ax.bar([i + 0.27 for i in x], [ideal for *_, ideal in sel], 0.27, label="ideal (Δt ratio)")
    ax.set_xticks(list(x), [f"{w}\n{c.replace('hv_bend_', '')}" for w, c, *_ in sel], rotation=30, ha="right",
                  fontsize=7)
    ax.set_ylabel(f"speedup, {sel[0][2]['threads'] if sel else 2} threads")
    ax.set_yscale("log")
    ax.legend(fontsize=7)
    save(fig, out, "speedup.png")


def plot_system_costs(out, rows):
    cases = [c for c in dict.fromkeys(r["case"] for r in rows) if not c.endswith("_full")]
    fig, axes = plt.subplots(1, len(cases), figsize=(4.5 * len(cases), 4.2), squeeze=False)
    for ax, case in zip(axes[0], cases):
        pts = [r for r in rows if r["case"] == case and r["threads"] == 1 and r["seed"] == 1]
        labels = [f"{r['config'].replace('+0', '')}{' ' + r['model'][:4] if r['model'] else ''}" for r in pts]
        bottom = [0.0] * len(pts)
        for g in GROUPS:
            h = [grouped(r)[g] for r in pts]
            if any(h):
                ax.bar(range(len(pts)), h, bottom=bottom, label=g)
                bottom = [b + v for b, v in zip(bottom, h)]
        ax.set_xticks(range(len(pts)), labels, rotation=60, ha="right", fontsize=6)
        ax.set_ylabel("system time [s], 1 thread")
        ax.set_title(case, fontsize=9)
        ax.legend(fontsize=6)
    save(fig, out, "system_costs.png")
