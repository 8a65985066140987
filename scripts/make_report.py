#!/usr/bin/env python3
"""results/REPORT.md: our numbers next to the paper's, and a verdict per claim of Sec. V.

    /usr/bin/python3 scripts/make_report.py RESULTS_DIR [--runtime-s SECONDS]

Every number is computed here from the run records and CSVs under RESULTS_DIR (layout of
scripts/reproduce_paper.sh: sim2/, sim1/, mapping/, regression/, ablation/, bench/); the only
literals are the paper's published values. Confidence intervals are 95%: Student-t for means
and differences of means (Welch), Wilson for failure rates. A claim with no data says so.
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "notebooks"))
import vantage_results as vr  # noqa: E402

# The paper's published numbers (Table II, Sim2: APE mean / RMSE [m]; Sec. V-A: θ_err bound).
PAPER_TABLE2 = {"pas": (0.783, 0.954), "usv": (1.036, 1.234), "mst": (0.343, 0.413),
                "rsdt": (0.194, 0.219), "iglov": (0.139, 0.167)}
PAPER_THETA_ERR_MAX = 0.133  # [rad]
PAPER_DEGREE = 6  # Table I: n
PAPER_INTERVAL_DEG = 11.46  # the 0.2 rad sample interval of Fig. 8
PAPER_IGLOV_YAW_BOUND = 0.5  # [rad] "yaw angles were smaller than 0.5 rad" (Sim1, Δ = -0.6)
PAPER_DEGENERATE_YAW = 3.0   # [rad] USV/MST "reach a high value about 3.0 rad"
WILSON_Z = 1.96


def fmt_ci(m, ci, digits=3):
    if m is None or not np.isfinite(m):
        return "—"
    return f"{m:.{digits}f}" + ("" if not np.isfinite(ci) else f" ± {ci:.{digits}f}")


def wilson(k, n):
    if n == 0:
        return float("nan"), float("nan")
    p = k / n
    den = 1 + WILSON_Z ** 2 / n
    c = (p + WILSON_Z ** 2 / (2 * n)) / den
    h = WILSON_Z * math.sqrt(p * (1 - p) / n + WILSON_Z ** 2 / (4 * n * n)) / den
    return max(0.0, c - h), min(1.0, c + h)


def welch_diff(a, b):
    """mean(a) - mean(b) and its 95% CI half-width (Welch–Satterthwaite dof)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        return float(np.mean(a) - np.mean(b)) if len(a) and len(b) else float("nan"), float("nan")
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    se = math.sqrt(va + vb)
    if se == 0:
        return float(a.mean() - b.mean()), 0.0
    dof = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return float(a.mean() - b.mean()), vr.t975(max(1, int(dof))) * se


def verdict(lo, hi, want_positive=True):
    """'supported' when the CI lies on the claimed side of 0, 'contradicted' on the other."""
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return "inconclusive (too few runs for a CI)"
    if (lo > 0) == want_positive and (hi > 0) == want_positive and lo * hi > 0:
        return "**supported**"
    if lo * hi > 0:
        return "**not supported** (the CI excludes the claim)"
    return "inconclusive (CI includes 0)"


class Report:
    def __init__(self):
        self.lines, self.claims = [], []

    def add(self, *lines):
        self.lines.extend(lines)

    def claim(self, text, ours, result):
        self.claims.append((text, ours, result))


def ok_values(runs, mask, metric="ape_rmse"):
    sub = runs[mask & (runs.outcome == "ok")]
    return sub[metric].dropna().to_numpy(float) if metric in sub else np.array([])


def max_abs_yaw(runs, mask):
    vals = []
    for _, r in runs[mask].iterrows():
        f = vr.artifact(r.dir, r.run_id, "gimbal.csv")
        if f.is_file():
            g = pd.read_csv(f)
            if len(g):
                vals.append(float(np.abs(g["yaw"]).max()))
    return np.asarray(vals)


def section_table2(rep, root):
    runs = vr.load_runs(root / "sim2")
    rep.add("## Table II — Sim2 APE per planner", "")
    if runs.empty:
        rep.add("No Sim2 records (`results/sim2`).", "")
        return
    rep.add("| planner | ok / runs | our mean [m] | paper mean | our RMSE [m] | paper RMSE |",
            "|---|---|---|---|---|---|")
    rmse = {}
    for p in vr.ordered(runs["planner.name"].unique(), vr.PLANNER_ORDER):
        m = runs["planner.name"] == p
        n, k = int(m.sum()), int((m & (runs.outcome == "ok")).sum())
        mean_m, mean_ci, _ = vr.mean_ci(ok_values(runs, m, "ape_mean"))
        r_m, r_ci, _ = vr.mean_ci(ok_values(runs, m, "ape_rmse"))
        rmse[p] = ok_values(runs, m, "ape_rmse")
        pm, pr = PAPER_TABLE2.get(p, (float("nan"),) * 2)
        rep.add(f"| {p} | {k} / {n} | {fmt_ci(mean_m, mean_ci)} | {pm:.3f} | "
                f"{fmt_ci(r_m, r_ci)} | {pr:.3f} |")
    rep.add("", "Mean ± 95% CI over the runs that kept tracking; lost runs are counted, not "
            "averaged.", "")
    if "iglov" in rmse:
        for other in [p for p in vr.PLANNER_ORDER if p != "iglov" and p in rmse]:
            d, ci = welch_diff(rmse[other], rmse["iglov"])
            k_lost = int(((runs["planner.name"] == other) & (runs.outcome != "ok")).sum())
            res = verdict(d - ci, d + ci)
            if not len(rmse[other]) and k_lost:
                res = "**supported** (every run lost tracking)"
            rep.claim(f"Sim2: IGLOV has lower APE RMSE than {other.upper()} (Table II)",
                      f"RMSE({other}) − RMSE(iglov) = {fmt_ci(d, ci)} m"
                      + f"; lost runs: {other} {k_lost}/{int((runs['planner.name'] == other).sum())}, "
                      f"iglov {int(((runs['planner.name'] == 'iglov') & (runs.outcome != 'ok')).sum())}"
                      f"/{int((runs['planner.name'] == 'iglov').sum())}", res)


def section_sim1(rep, root):
    runs = vr.load_runs(root / "sim1")
    rep.add("## Sim1 — APE vs offset (Fig. 10) and gimbal yaw (Fig. 11)", "")
    if runs.empty or "experiment.offset" not in runs:
        rep.add("No Sim1 offset records (`results/sim1`).", "")
        return
    offs = sorted(runs["experiment.offset"].dropna().unique(), reverse=True)
    planners = vr.ordered(runs["planner.name"].unique(), vr.PLANNER_ORDER)
    rep.add("| planner | " + " | ".join(f"Δ={o:+.1f}" for o in offs) + " |",
            "|---|" + "---|" * len(offs))
    for p in planners:
        cells = []
        for o in offs:
            m = (runs["planner.name"] == p) & (runs["experiment.offset"] == o)
            n, lost = int(m.sum()), int((m & (runs.outcome != "ok")).sum())
            mm, ci, _ = vr.mean_ci(ok_values(runs, m))
            cells.append(fmt_ci(mm, ci) + (f" ({lost}/{n} lost)" if lost else ""))
        rep.add(f"| {p} | " + " | ".join(cells) + " |")
    rep.add("", "APE RMSE [m], mean ± 95% CI over runs that kept tracking.", "")

    for p in ("usv", "mst"):
        m = runs["planner.name"] == p
        n, lost = int(m.sum()), int((m & (runs.outcome != "ok")).sum())
        if n:
            lo, hi = wilson(lost, n)
            res = ("**supported**" if lo > 0.5 else "**not supported**" if hi < 0.5
                   else "inconclusive")
            rep.claim(f"Sim1: {p.upper()} fails to localise (paper: all runs fail)",
                      f"{lost}/{n} runs lost tracking (rate 95% CI [{lo:.2f}, {hi:.2f}])", res)
            y = max_abs_yaw(runs, m & (runs["experiment.offset"] == min(offs)))
            if len(y):
                ym, yci, _ = vr.mean_ci(y)
                res = ("**supported**" if ym - (yci if np.isfinite(yci) else 0) > np.pi / 2
                       else "**not supported**")
                rep.claim(f"Sim1 Δ={min(offs)}: {p.upper()} degenerates — the camera turns to "
                          f"the back (paper: yaw ≈ {PAPER_DEGENERATE_YAW} rad)",
                          f"max abs(yaw) per run {fmt_ci(ym, yci, 2)} rad (> π/2 = looking back)",
                          res)
    m_r = runs["planner.name"] == "rsdt"
    sub = runs[m_r & (runs.outcome == "ok")].dropna(subset=["ape_rmse"])
    if len(sub) >= 3 and sub["experiment.offset"].nunique() >= 2:
        x, y = sub["experiment.offset"].to_numpy(float), sub["ape_rmse"].to_numpy(float)
        slope, intercept = np.polyfit(x, y, 1)
        resid = y - (slope * x + intercept)
        se = math.sqrt(resid.var(ddof=2) / ((x - x.mean()) ** 2).sum()) if len(x) > 2 else np.nan
        ci = vr.t975(len(x) - 2) * se
        rep.claim("Sim1: RSDT degrades as Δ decreases (APE grows towards the pools)",
                  f"slope dAPE/dΔ = {fmt_ci(slope, ci, 4)} m/m over {len(x)} ok runs "
                  f"(negative = degrades)", verdict(slope - ci, slope + ci, want_positive=False))
    m_i = runs["planner.name"] == "iglov"
    y = max_abs_yaw(runs, m_i & (runs["experiment.offset"] == min(offs)))
    if len(y):
        ym, yci, _ = vr.mean_ci(y)
        hi = ym + (yci if np.isfinite(yci) else 0)
        rep.claim(f"Sim1 Δ={min(offs)}: IGLOV yaw stays below {PAPER_IGLOV_YAW_BOUND} rad",
                  f"max abs(yaw) per run {fmt_ci(ym, yci, 2)} rad ({len(y)} runs)",
                  "**supported**" if hi < PAPER_IGLOV_YAW_BOUND else "**not supported**")
    if "yaw_command_step_rms_rad" in runs:
        a = ok_values(runs, m_r, "yaw_command_step_rms_rad")
        b = ok_values(runs, m_i, "yaw_command_step_rms_rad")
        if len(a) and len(b):
            d, ci = welch_diff(a, b)
            rep.claim("Sim1: RSDT's yaw commands ripple more than IGLOV's (smoothness cost)",
                      f"RMS yaw-command step rsdt − iglov = {fmt_ci(d, ci, 4)} rad",
                      verdict(d - ci, d + ci))
    for o in offs:
        mi = (runs["experiment.offset"] == o)
        best = None
        for p in planners:
            v = ok_values(runs, mi & (runs["planner.name"] == p))
            lost = int((mi & (runs["planner.name"] == p) & (runs.outcome != "ok")).sum())
            if len(v) and not lost and (best is None or v.mean() < best[1]):
                best = (p, v.mean())
        if best:
            rep.add(f"- Δ={o:+.1f}: lowest mean APE without lost runs: **{best[0]}** "
                    f"({best[1]:.3f} m)")
    rep.add("")
    if "pas" in planners:
        pos = runs["experiment.offset"] > 0
        m = (runs["planner.name"] == "pas") & pos
        n, lost = int(m.sum()), int((m & (runs.outcome != "ok")).sum())
        if n:
            rep.claim("Sim1: PAS localises well with positive Δ",
                      f"{lost}/{n} runs lost at Δ>0; APE {fmt_ci(*vr.mean_ci(ok_values(runs, m))[:2])} m",
                      "**supported**" if lost == 0 else "**not supported**")


def section_mapping(rep, root):
    runs = vr.load_runs(root / "mapping")
    rep.add("## Mapping evaluation (Fig. 7)", "")
    if runs.empty or "gain.layer" not in runs:
        rep.add("No map-eval records with `gain.layer` (`vantage map-eval`); the Fisher-only "
                "claim is not evaluated.", "")
        return
    vals = {l: ok_values(runs, runs["gain.layer"] == l) for l in vr.ordered(
        runs["gain.layer"].unique(), vr.LAYER_ORDER)}
    rep.add("| layer | ok / runs | APE RMSE [m] |", "|---|---|---|")
    for l, v in vals.items():
        n = int((runs["gain.layer"] == l).sum())
        rep.add(f"| {l} | {len(v)} / {n} | {fmt_ci(*vr.mean_ci(v)[:2])} |")
    rep.add("")
    if "fisher" in vals:
        for other in [l for l in vals if l != "fisher"]:
            d, ci = welch_diff(vals["fisher"], vals[other])
            rep.claim(f"Fig. 7: the Fisher-only map gives a larger APE than the {other} map",
                      f"APE(fisher) − APE({other}) = {fmt_ci(d, ci, 4)} m", verdict(d - ci, d + ci))


def section_mapping_variants(rep, root):
    """Fig. 7 per Fisher computation (map.fisher) and FIM block (map.block), issue 15."""
    base = root / "mapping_variants"
    rep.add("## Mapping evaluation per Fisher computation and block (Fig. 7, issue 15)", "")
    dirs = sorted(d for d in base.glob("*") if (d / "runs").is_dir()) if base.is_dir() else []
    if not dirs:
        rep.add("No records (`results/mapping_variants`).", "")
        return
    layers = None
    rows = []
    for d in dirs:
        runs = vr.load_runs(d)
        if runs.empty or "gain.layer" not in runs:
            continue
        layers = layers or vr.ordered(runs["gain.layer"].unique(), vr.LAYER_ORDER)
        fisher, block = d.name.rsplit("_", 1) if "_" in d.name else (d.name, "?")  # <fisher>_<block>
        cells = []
        for l in layers:
            m = runs["gain.layer"] == l
            v = ok_values(runs, m)
            cells.append(f"{fmt_ci(*vr.mean_ci(v)[:2], 4)} ({len(v)}/{int(m.sum())})")
        rows.append(f"| {fisher} | {block} | " + " | ".join(cells) + " |")
    if not rows:
        rep.add("No map-eval records with `gain.layer`.", "")
        return
    rep.add("| map.fisher | map.block | " + " | ".join(layers) + " |",
            "|---|---|" + "---|" * len(layers))
    rep.add(*rows)
    rep.add("", "APE RMSE [m], mean ± 95% CI (ok runs / runs) of the planner on each map layer "
            "(docs/planning.md: `paper` is Eq. 3–5, `release` the authors' code).", "")


def section_regression(rep, root):
    csv = root / "regression" / "regression.csv"
    rep.add("## Regression accuracy (Fig. 8)", "")
    if not csv.is_file():
        rep.add("No `regression/regression.csv` (`vantage regression-eval`); θ_err not evaluated.", "")
        return
    df = pd.read_csv(csv)
    t = df.groupby("degree").theta_err.agg(["mean", "max", "count"])
    rep.add("| degree | θ_err mean [rad] | θ_err max [rad] | cases |", "|---|---|---|---|")
    for deg, r in t.iterrows():
        rep.add(f"| {deg} | {r['mean']:.4f} | {r['max']:.4f} | {int(r['count'])} |")
    rep.add("")
    # The paper's setting: n = 6 (Table I), samples every 0.2 rad (11.46°).
    sel = df[(df.degree == PAPER_DEGREE) & (np.abs(df.interval_deg - PAPER_INTERVAL_DEG) < 0.01)]
    label = f"n = {PAPER_DEGREE}, Δθ = {PAPER_INTERVAL_DEG}°"
    if sel.empty:
        sel, label = df, "all degrees and intervals (the paper's setting was not run)"
    mx = float(sel.theta_err.max())
    rep.claim(f"Fig. 8: θ_err ≤ {PAPER_THETA_ERR_MAX} rad ({label})",
              f"max θ_err {mx:.4f} rad over {len(sel)} locations",
              "**supported**" if mx <= PAPER_THETA_ERR_MAX else "**not supported**")


def section_planning_time(rep, root):
    f = root / "bench" / "vantage_planning_bench.json"
    rep.add("## Planning time vs map size (Fig. 12)", "")
    if not f.is_file():
        rep.add("No planning benchmark JSON.", "")
        return
    df = vr.load_planning_bench(f)
    if df.empty:
        rep.add("Planning benchmark JSON has no planner benchmarks.", "")
        return
    pv = df.pivot_table(index="planner", columns="voxels", values="cpu_ms", aggfunc="mean")
    rep.add("| planner | " + " | ".join(f"{int(v):.0e} voxels" for v in pv.columns) + " |",
            "|---|" + "---|" * len(pv.columns))
    for p, r in pv.iterrows():
        rep.add(f"| {p} | " + " | ".join(f"{x:.3g} ms" for x in r) + " |")
    rep.add("", "CPU time per planning cycle (one benchmark run; no CI).", "")
    cols = list(pv.columns)
    if len(cols) >= 2:
        for p in ("usv", "mst"):
            if p in pv.index:
                g = pv.loc[p, cols[-1]] / pv.loc[p, cols[0]]
                rep.claim(f"Fig. 12: {p.upper()} planning time grows with the map size",
                          f"×{g:.2f} from {int(cols[0])} to {int(cols[-1])} voxels",
                          "**supported**" if g > 1.5 else "**not supported**")
    iglov = [p for p in pv.index if p.startswith("iglov")]
    if "rsdt" in pv.index and iglov:
        for p in iglov:
            ratio = pv.loc[p] / pv.loc["rsdt"]
            rep.claim(f"Fig. 12: {p} takes more time than RSDT (fitting + optimisation)",
                      "ratio " + ", ".join(f"{x:.2f}" for x in ratio),
                      "**supported**" if (ratio > 1).all() else "**not supported**")
        if {"usv", "mst"} & set(pv.index):
            slow = [p for p in ("usv", "mst") if p in pv.index]
            ok = all(pv.loc[s, cols[-1]] > pv.loc[q, cols[-1]] for s in slow
                     for q in iglov + ["rsdt"])
            rep.claim("Fig. 12: RSDT and IGLOV cost less than USV and MST (largest map)",
                      ", ".join(f"{p} {pv.loc[p, cols[-1]]:.3g} ms" for p in pv.index),
                      "**supported**" if ok else "**not supported**")


def section_ablation(rep, root):
    runs = vr.load_runs(root / "ablation")
    rep.add("## Ablation — IGLOV solver × polynomial degree (Sim2)", "")
    if runs.empty or "solver.name" not in runs:
        rep.add("No ablation records.", "")
        return
    rep.add("| solver | degree | ok / runs | APE RMSE [m] | planning time [ms] |",
            "|---|---|---|---|---|")
    for (s, d), g in runs.groupby(["solver.name", "polynomial.degree"]):
        ok = g[g.outcome == "ok"]
        rep.add(f"| {s} | {int(d)} | {len(ok)} / {len(g)} | {fmt_ci(*vr.mean_ci(ok.ape_rmse)[:2])}"
                f" | {fmt_ci(*vr.mean_ci(ok.planning_time_mean_ms)[:2], 2)} |")
    rep.add("")


def _variant_row(rep, runs, m, scen, off, label):
    """One variant's row (APE over the runs that kept tracking, yaw over every run) and, at
    Sim1 with Δ < 0, its verdict on the paper's Fig. 11 claim."""
    n = int(m.sum())
    if not n:
        return
    k = int((m & (runs.outcome == "ok")).sum())
    r_m, r_ci, _ = vr.mean_ci(ok_values(runs, m))

    # Yaw over every run (a lost run's log up to the loss is still its behaviour).
    def all_runs(metric):
        return runs[m][metric].dropna().to_numpy(float) if metric in runs else np.array([])
    y_m, y_ci, _ = vr.mean_ci(all_runs("yaw_abs_mean_rad"))
    b_m, b_ci, _ = vr.mean_ci(all_runs("yaw_behind_share"))
    mx = max_abs_yaw(runs, m)
    x_m, x_ci, _ = vr.mean_ci(mx)
    paper = (f"yaw < {PAPER_IGLOV_YAW_BOUND}" if scen == "sim1" and off < 0 else
             f"RMSE {PAPER_TABLE2['iglov'][1]:.3f}" if scen == "sim2" and off == 0 else "")
    rep.add(f"| {scen} | {off:+.1f} | {label} | {k} / {n} | {fmt_ci(r_m, r_ci)} | "
            f"{fmt_ci(y_m, y_ci, 2)} | {fmt_ci(b_m, b_ci, 2)} | {fmt_ci(x_m, x_ci, 2)} | {paper} |")
    if scen == "sim1" and off < 0 and len(mx):
        hi = x_m + (x_ci if np.isfinite(x_ci) else 0)
        rep.claim(f"Sim1 Δ={off}: IGLOV ({label}) yaw stays below {PAPER_IGLOV_YAW_BOUND} rad",
                  f"max abs(yaw) per run {fmt_ci(x_m, x_ci, 2)} rad ({len(mx)} runs)",
                  "**supported**" if hi < PAPER_IGLOV_YAW_BOUND else "**not supported**")


VARIANT_HEADER = ("| scenario | Δ | {} | ok / runs | APE RMSE [m] | mean abs(yaw) [rad] | "
                  "share abs(yaw) > π/2 | max abs(yaw) per run [rad] | paper |")
VARIANT_NOTE = ("Mean ± 95% CI; APE over the runs that kept tracking, yaw over every run (up to "
                "its loss).")


def section_variants(rep, root):
    """IGLOV as written vs as released (issue 15): each preset beside the paper's Fig. 11 claim
    (yaw below 0.5 rad at Sim1 Δ = −0.6) and Table II (Sim2 IGLOV RMSE)."""
    runs = vr.load_runs(root / "iglov_variants")
    rep.add("## IGLOV variants — as written and as released (issue 15)", "")
    if runs.empty or "planner.preset" not in runs:
        rep.add("No variant records (`results/iglov_variants`, "
                "configs/sweeps/iglov_variants.yaml).", "")
        return
    rep.add(VARIANT_HEADER.format("preset"), "|---|---|---|---|---|---|---|---|---|")
    presets = vr.ordered(runs["planner.preset"].unique(), ["paper", "release", "release_fixed"])
    for scen in sorted(runs["experiment.scenario"].dropna().unique()):
        for off in sorted(runs["experiment.offset"].dropna().unique(), reverse=True):
            for pre in presets:
                m = ((runs["experiment.scenario"] == scen) & (runs["experiment.offset"] == off)
                     & (runs["planner.preset"] == pre))
                _variant_row(rep, runs, m, scen, off, pre)
    rep.add("", VARIANT_NOTE + " Presets: docs/planning.md.", "")


def section_variant_axes(rep, root):
    """The paper preset's degeneration axes (issue 15): sector half-angle θ_max × the reading of
    λ_d, beside the same claims (configs/sweeps/iglov_variants_paper_axes.yaml)."""
    runs = vr.load_runs(root / "iglov_axes")
    if runs.empty or "sampling.theta_max_deg" not in runs:
        return  # an optional part (--parts variants_axes)
    # Run parameters are read as written ("90"): the angle as a number, for order and format.
    runs["sampling.theta_max_deg"] = runs["sampling.theta_max_deg"].astype(float)
    rep.add("## IGLOV paper preset — sector half-angle × λ_d reading (issue 15)", "")
    shas = sorted({str(s) for s in runs["git_sha"].dropna().unique()}) if "git_sha" in runs else []
    rep.add(f"{len(runs)} runs of configs/sweeps/iglov_variants_paper_axes.yaml"
            + (f" (git {', '.join(shas)})" if shas else "") + ".", "")
    rep.add(VARIANT_HEADER.format("θ_max [deg], λ_d"), "|---|---|---|---|---|---|---|---|---|")
    readings = vr.ordered(runs["gain.penalty"].unique(), ["per_sample", "per_circle", "global"])
    for scen in sorted(runs["experiment.scenario"].dropna().unique()):
        for off in sorted(runs["experiment.offset"].dropna().unique(), reverse=True):
            for th in sorted(runs["sampling.theta_max_deg"].dropna().unique(), reverse=True):
                for pen in readings:
                    m = ((runs["experiment.scenario"] == scen) & (runs["experiment.offset"] == off)
                         & (runs["sampling.theta_max_deg"] == th) & (runs["gain.penalty"] == pen))
                    _variant_row(rep, runs, m, scen, off, f"{th:g}, {pen}")
    rep.add("", VARIANT_NOTE + " λ_d readings and θ_max: docs/planning.md \"Ablation axes\".", "")


# Sections of optional parts (reproduce_paper.sh --parts): their sweeps may be run on their own
# and their section put into an existing report with --only NAME --into REPORT.md.
OPTIONAL_SECTIONS = {"variant_axes": section_variant_axes}


def update_section(results, name, report_path):
    if report_path is None:
        sys.exit("make_report.py: --only needs --into REPORT.md")
    body = Report()
    OPTIONAL_SECTIONS[name](body, results)
    if not body.lines:
        sys.exit(f"make_report.py: {results} has no records for section {name}")
    section = "\n".join(body.lines).rstrip() + "\n"
    heading = body.lines[0]
    text = report_path.read_text()
    start = text.find(heading + "\n")
    if start >= 0:
        end = text.find("\n## ", start + len(heading))
        tail = text.find("\nFigures: `figures/`", start)
        stop = min(x for x in (end, tail, len(text)) if x >= 0)
        text = text[:start] + section + text[stop + 1:] if stop < len(text) else text[:start] + section
    else:
        anchor = text.rfind("\nFigures: `figures/`")
        anchor = len(text) if anchor < 0 else anchor + 1
        text = text[:anchor] + section + "\n" + text[anchor:]
    report_path.write_text(text)
    print(f"wrote section {name} ({len(body.lines)} lines) into {report_path}")
    return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results", type=Path)
    ap.add_argument("--runtime-s", type=float)
    ap.add_argument("--parts", help="the experiments reproduce_paper.sh ran (its --parts)")
    ap.add_argument("--only", choices=sorted(OPTIONAL_SECTIONS),
                    help="regenerate one optional section from RESULTS and put it into --into "
                         "(replacing that section if the report has it, else appending it)")
    ap.add_argument("--into", type=Path, help="the report --only writes into")
    a = ap.parse_args()
    if a.only is not None:
        return update_section(a.results, a.only, a.into)
    rep = Report()
    root = a.results
    body = Report()
    for section in (section_table2, section_sim1, section_mapping, section_mapping_variants,
                    section_regression,
                    section_planning_time, section_ablation, section_variants,
                    section_variant_axes):
        section(body, root)
    out = ["# vantage vs the paper (Wang et al., TMECH 2023, Sec. V)", "",
           "Generated by `scripts/make_report.py` from the records in this folder; nothing here "
           "is hand-written. The simulation is vantage's own feature-level model (not Gazebo + "
           "ORB-SLAM2) and was not tuned towards the paper: agreement in trends matters, "
           "absolute APE values are not comparable.", ""]
    if a.runtime_s is not None:
        out += [f"Total run time of `scripts/reproduce_paper.sh`: {a.runtime_s / 60:.1f} min "
                f"({a.runtime_s:.0f} s).", ""]
    all_parts = ("sim2,sim1,mapping,mapping_variants,ablation,variants,regression,worlds,"
                 "map_layers,bench").split(",")
    if a.parts is not None:
        ran = [p for p in a.parts.split(",") if p]
        skipped = [p for p in all_parts if p not in ran]
        if skipped:
            out += [f"Experiments run: {', '.join(ran)}. **Not run in this reproduction** "
                    f"(`--parts`): {', '.join(skipped)}; their sections below say so.", ""]
    out += ["## Claims", "", "| claim | ours (95% CI) | verdict |", "|---|---|---|"]
    out += [f"| {c} | {o} | {v} |" for c, o, v in body.claims]
    if not body.claims:
        out.append("| (no data) | | |")
    out += [""] + body.lines
    out += ["Figures: `figures/` (see docs/reproduction.md). Tables: `tables/`."]
    (root / "REPORT.md").write_text("\n".join(out) + "\n")
    print(f"wrote {root / 'REPORT.md'} ({len(body.claims)} claims)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
