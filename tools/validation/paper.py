"""The paper's cases (2D short and long, mu^T/mu, 3D): their runs, the budget split, convergence,
the shifting channels, the closure's origin, the sound-speed variant, and their checks."""
import os
import re

import matplotlib.pyplot as plt
import numpy as np
import run_archive
import run_summary

from validation.common import (T_PAPER, MU_TIMES, RunData, extreme, integral,
                               COST_HEADER, cost, percent_share, fmt, savefig, R)


T3 = ["end_time=0.4608"]  # 3 T of the paper's motion law (T = 1 / 6.51 Hz)


MU_N = dict(oil=15, water=15)


C0_HIGH = 80.0  # m/s, the sound-speed variant of the paper's 2D oil case (the paper: 40 m/s)


MU_SETS = [f"end_time={5.25 * T_PAPER:.5f}", f"output.snapshot_interval={T_PAPER / 10:.7f}"]


PAPER_HEADER = ["run", "N (particles)", "t_end / T", "E_D / dE", "viscous / sub-grid / numerical (= diffusion + shifting) (/ dE)",
                "W_ext^dyn / dE", "E_D - W_ext^dyn", "W_wall_pressure / dE", "closure at t_end / largest (/ dE)", "particles put back",
                COST_HEADER]


def finished(rd):
    """The run got to its end_time and its summary says completed. validate.py marks "partial:" every
    run that is not complete under the current run key, so also one that finished with an earlier
    build (the suite would run it again): that says whether to run it, not whether it stopped."""
    return (rd.summary.get("status", "").startswith("completed")
            and rd.ts["time"][-1] >= rd.case.get("end_time", np.inf) * (1 - 1e-9))  # a digest keeps 10 digits of t


def paper_runs(folders):
    """The table rows of the paper's case (2D or 3D) and, per run id, (RunData, final values / dE,
    partial); plus (id, t/T, time series, dE) for the plots."""
    rows, finals, plotted = [], {}, []
    for rid, folder in folders:
        if folder is None:
            rows.append([rid, "not run yet"] + [""] * (len(PAPER_HEADER) - 2))
            continue
        rd = RunData(folder.removeprefix("partial:"))
        partial = folder.startswith("partial:") and not finished(rd)
        ts = rd.ts
        dE = float(rd.derived["dE"])
        T = 1.0 / rd.case["motion"]["frequency"]
        t_target = rd.case.get("end_time", 0)
        e = {c: ts[c][-1] / dE for c in ("E_D", "E_D_V", "E_D_turb", "E_D_delta", "E_D_shift", "W_ext_dyn", "W_wall_pressure")}
        e["closure_rel"] = ts["closure_rel"][-1]  # already / dE
        worst = extreme(rd, "closure_rel", "absmax")
        c = cost(rd)
        t_end = f"{ts['time'][-1] / T:.2f}" + (f" (**incomplete**: stopped, of {t_target / T:.2f})" if partial else "")
        rows.append([rid, f"{rd.N} ({rd.n})", t_end, fmt(e["E_D"], ".3f"),
                     " / ".join(fmt(e[k], ".3f") for k in ("E_D_V", "E_D_turb")) + " / "
                     + f"{fmt(e['E_D_delta'] + e['E_D_shift'], '.3f')} ({fmt(e['E_D_delta'], '.3f')} {e['E_D_shift']:+.3f})",
                     fmt(e["W_ext_dyn"], ".3f"), fmt(e["E_D"] - e["W_ext_dyn"], ".3f"), fmt(e["W_wall_pressure"], ".2g"),
                     f"{e['closure_rel']:.2e} / {worst:.2e}",
                     str(int(rd.summary["particles put back inside the tank"])) if "particles put back inside the tank" in rd.summary else "—",
                     f"{fmt(c['wall'], '.0f')} s / {fmt(c['rate'], '.3g')}"])
        finals[rid] = (rd, e, partial)
        plotted.append((rid, ts["time"] / T, ts, dE))
    return rows, finals, plotted


def draw_budget(a1, a2, plotted, tag=""):
    """E_D (solid) and W_ext^dyn (dashed) over dE on a1, the closure residual on a2; one colour per
    run, returned by run id. Ten runs stay apart this way; with matplotlib's cycle drawing two
    lines per run, colours repeated from the sixth run on."""
    colours = {rid: f"C{i % 10}" for i, (rid, *_) in enumerate(plotted)}
    for rid, tt, ts, dE in plotted:
        a1.plot(tt, ts["E_D"] / dE, color=colours[rid], label=f"E_D, {tag}{rid}")
        a1.plot(tt, ts["W_ext_dyn"] / dE, "--", color=colours[rid], label=f"W_ext^dyn, {tag}{rid}")
        a2.plot(tt, ts["closure_rel"], color=colours[rid], label=rid)
    return colours


def label_axes(*axes):
    """(axis, y label) pairs of time plots: t / T on x, a small legend."""
    for ax, ylabel in axes:
        ax.set_xlabel("t / T")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)


def convergence(finals, form=None):
    """E_D with N per fluid: at t_f for the complete runs, and at the latest time that every run
    past 2 T reached (interrupted ones included), with the split; the check on the two finest
    complete levels (the tolerance of issue 4 is for N = 50 against 75, oil). With form, the runs
    `{fluid}_N{n}_{form}` of a variant scheme instead, without checks."""
    rows, checks = [], []
    pattern = r"{}_N\d+" + (f"_{form}" if form else "")
    at = lambda rd, t, k: float(np.interp(t, rd.ts["time"], rd.ts[k])) / float(rd.derived["dE"])
    T = lambda rd: 1.0 / rd.case["motion"]["frequency"]
    for fl in ("oil", "water"):
        runs = sorted((finals[r][0].N, r) for r in finals if re.fullmatch(pattern.format(fl), r))
        past2 = [(n, r) for n, r in runs if finals[r][0].ts["time"][-1] >= 2 * T(finals[r][0])]
        if not past2:
            continue
        t_c = min(finals[r][0].ts["time"][-1] for _, r in past2)
        prev_f = prev_c = None
        for n, r in past2:
            rd, e, partial = finals[r]
            ec = at(rd, t_c, "E_D")
            split = " / ".join(fmt(at(rd, t_c, k), ".3f") for k in ("E_D_V", "E_D_turb")) + " / " + \
                fmt(at(rd, t_c, "E_D_delta") + at(rd, t_c, "E_D_shift"), ".3f")
            ef = None if partial else e["E_D"]
            rows.append([f"{fl}, {form} form" if form else fl, n, f"{rd.ts['time'][-1] / T(rd):.2f}" + (" (stopped)" if partial else ""),
                         fmt(ef, ".3f") if ef is not None else "—",
                         f"{100 * (ef / prev_f - 1):+.2f}%" if ef is not None and prev_f else "—",
                         f"{t_c / T(rd):.2f}", fmt(ec, ".3f"), f"{100 * (ec / prev_c - 1):+.2f}%" if prev_c else "—", split])
            prev_c = ec
            if ef is not None:
                prev_f = ef
        complete = [(n, finals[r][1]["E_D"]) for n, r in runs if not finals[r][2]]
        if len(complete) >= 2 and not form:
            (n1, e1), (n2, e2) = complete[-2], complete[-1]
            var = abs(e2 / e1 - 1)
            finest = (n1, n2) == (50, 75)
            checks.append(dict(
                name=f"2D {fl}: E_D(t_f) between N = {n1} and {n2}"
                     + ("" if finest else " (the finest complete levels; the tolerance is for N = 50 and 75)"),
                measured=f"{100 * var:.2f}%", reference="converged (paper: oil yes, water no)", error=f"{100 * var:.2f}%",
                tolerance="3%" if fl == "oil" else "— (paper: not converged)",
                passed=bool(var <= 0.03) if (fl == "oil" and finest) else None))
    if not rows:
        return None, checks
    return dict(header=["fluid", "N", "t_end / T", "E_D(t_f) / dE", "change from the coarser N", "t_c / T (every level)",
                        "E_D(t_c) / dE", "change from the coarser N", "viscous / sub-grid / numerical at t_c (/ dE)"],
                rows=rows), checks


SHIFT_HEADER = ["run", "t_end / T", "E_D_shift / dE (RK4)", "-integral P_shift dt / dE (trapezoid)",
                "of which: continuity, E_C channel", "momentum, E_K channel", "potential"]


def shifting_channels(finals):
    """Where the shifting term (P(du) of docs/scheme.md, section 6) takes its energy from: its ALE
    continuity part (p/rho times the ALE density change, an exchange with E_C: P_shift_mass),
    its potential part (P_shift_pot) and the rest (the ALE momentum part, an exchange with E_K),
    each as -integral dt / dE (positive = dissipated). The time series holds the powers at the
    start of each step, so the trapezoidal integral only approximates the RK4 one (E_D_shift),
    which is given next to it."""
    rows = []
    for rid, (rd, e, partial) in finals.items():
        ts = rd.ts
        try:
            if len(ts["P_shift_mass"]) < 2:
                continue
        except (KeyError, ValueError):  # a time series written before the column existed
            continue
        dE = float(rd.derived["dE"])
        T = 1.0 / rd.case["motion"]["frequency"]
        D = lambda k: -integral(rd, k) / dE  # trapezoid
        total, mass, pot = D("P_shift"), D("P_shift_mass"), D("P_shift_pot")
        rows.append([rid, f"{ts['time'][-1] / T:.2f}" + (" (stopped)" if partial else ""), fmt(e["E_D_shift"], ".3f"),
                     fmt(total, ".3f"), fmt(mass, ".3f"), fmt(total - mass - pot, ".3f"), fmt(pot, ".3f")])
    return dict(header=SHIFT_HEADER, rows=rows) if rows else None


CLOSURE_HEADER = ["run", "t / T", "closure / dE", "closure / E_D", "correlation of its growth with that of: E_D", "diffusion",
                  "shifting", "put-back energy", "share in the 10% largest blocks", "blocks where it falls"]


def closure_origin(runs):
    """Where the closure residual (the time-integration error, put-backs already booked in
    E_wall_clip) grows: per block of the digests (run_archive.make_blocks, T/50) after 1.2 T
    (before, the liquid barely moves), the correlation of its growth with the growth of E_D, of
    its density-diffusion and shifting parts and of the put-back energy |dE_wall_clip|, and how
    much of it the 10% largest blocks hold. (A digest keeps a block's last pressure, not its
    largest, so impacts are not a column.)
    runs: (id, RunData, t_end) with t_end the last time compared (a 2D run is cut at its 3D partner's)."""
    rows = []
    for rid, rd, t_end in runs:
        ts, T, dE = rd.ts, 1.0 / rd.case["motion"]["frequency"], float(rd.derived["dE"])
        t = np.asarray(ts["time"], float)
        window = (t >= 1.2 * T) & (t <= t_end)
        if not window.any():  # a run that has not reached 1.2 T yet (a long run in progress)
            continue
        blocks = run_archive.make_blocks(ts[window], T / run_archive.BLOCKS_PER_PERIOD)
        if len(blocks["time"]) < 11:
            continue
        grow = lambda c: np.diff(np.asarray(blocks[c], float))
        d_cl = grow("closure")
        corr = lambda x: fmt(np.corrcoef(d_cl, x)[0, 1], ".2f") if np.std(x) > 0 else "—"
        top = np.sort(d_cl)[::-1][:max(1, len(d_cl) // 10)].sum() / d_cl.sum()
        cl, ed = float(blocks["closure"][-1]), float(blocks["E_D"][-1])
        rows.append([rid, f"{blocks['time'][-1] / T:.2f}", fmt(cl / dE, ".2e"), fmt(cl / ed, ".1e"), corr(grow("E_D")),
                     corr(grow("E_D_delta")), corr(grow("E_D_shift")), corr(np.abs(grow("E_wall_clip"))),
                     f"{100 * top:.0f}%", f"{int(np.sum(d_cl < 0))} of {len(d_cl)}"])
    return dict(header=CLOSURE_HEADER, rows=rows) if rows else None


C0_RUNS = r"oil_N22(_c0_[0-9.]+|_spread)?"


C0_HEADER = ["run", "c0 [m/s]", "t_end / T", "steps", "smallest dt [s]", "smallest wc_ratio (eq. 4 wants >= 10)",
             "E_D at 2 T / 3 T / t_end (/ dE)", "viscous / sub-grid / diffusion / shifting at t_end (/ dE)",
             "W_ext^dyn(t_end) / dE", "largest closure / dE", COST_HEADER]


def sound_speed(finals):
    """The paper's 2D oil case at N = 22 with its c0 and with C0_HIGH: what eq. (4)'s margin
    changes (the runs `oil_N22` and `oil_N22_c0_<c0>`), next to the spread of runs at the same c0
    (`oil_N22_spread`)."""
    rows = []
    for rid in sorted((r for r in finals if re.fullmatch(C0_RUNS, r)), key=len):
        rd, e, partial = finals[rid]
        dE, T = float(rd.derived["dE"]), 1.0 / rd.case["motion"]["frequency"]
        at = lambda tT: fmt(float(np.interp(tT * T, rd.ts["time"], rd.ts["E_D"])) / dE, ".3f") \
            if rd.ts["time"][-1] >= tT * T else "—"
        c = cost(rd)
        rows.append([rid, fmt(float(rd.case["scheme"]["c0"]), "g"),
                     f"{rd.ts['time'][-1] / T:.2f}" + (" (stopped)" if partial else ""), str(int(rd.ts["step"][-1])),
                     f"{extreme(rd, 'dt', 'min'):.2g}", f"{extreme(rd, 'wc_ratio', 'min'):.2f}",
                     f"{at(2)} / {at(3)} / {fmt(e['E_D'], '.3f')}",
                     " / ".join(fmt(e[k], ".3f") for k in ("E_D_V", "E_D_turb", "E_D_delta", "E_D_shift")),
                     fmt(e["W_ext_dyn"], ".3f"), f"{extreme(rd, 'closure_rel', 'absmax'):.2e}",
                     f"{fmt(c['wall'], '.0f')} s / {fmt(c['rate'], '.3g')}"])
    return dict(header=C0_HEADER, rows=rows) if len(rows) > 1 else None


def post_paper_2d(folders, figdir, quick=False):
    res = dict(tables=[], checks=[], figures=[], text=[])
    rows, finals, plotted = paper_runs(folders)
    res["tables"].append(dict(header=PAPER_HEADER, rows=rows))
    if "oil_N22_3T" in finals:
        rd, e, partial = finals["oil_N22_3T"]
        worst = extreme(rd, "closure_rel", "absmax")
        T = 1.0 / rd.case["motion"]["frequency"]
        upto = f" (run incomplete: up to {rd.ts['time'][-1] / T:.2f} T)" if partial else ""
        # Budget closure: the time-integration error of the energy budget, against 1% of dE.
        res["checks"].append(dict(name="oil N = 22 to 3 T: largest closure residual of the energy budget" + upto,
                                  measured=f"{worst:.3g} dE", reference="0", error=f"{worst:.3g} dE",
                                  tolerance="0.005 dE", passed=bool(worst <= 0.005 and not partial)))
        # The paper's free-surface shifting (issue 51): the shifting is no longer a source of the
        # order of E_D (it was -1.9 dE of 2.0 under the earlier rule), and the numerical part of
        # E_D dissipates.
        shift, numerical = e["E_D_shift"], e["E_D_delta"] + e["E_D_shift"]
        for name, measured, ok, tol in (
                ("shifting energy E_D_shift", f"{shift:.3f} dE", shift > -0.3, "> -0.3 dE"),
                ("numerical part E_D_delta + E_D_shift", f"{numerical:.3f} dE", numerical > 0, "> 0")):
            res["checks"].append(dict(name=f"oil N = 22 to 3 T: {name}" + upto, measured=measured, reference="—",
                                      error="—", tolerance=tol, passed=bool(ok and not partial)))
    table, checks = convergence(finals)
    if table:
        res["tables"].append(table)
    res["checks"] += checks
    if (table := convergence(finals, form="difference")[0]):
        res["tables"].append(table)
    if (table := sound_speed(finals)):
        res["tables"].append(table)
    if (table := shifting_channels(finals)):
        res["tables"].append(table)
    if not any(c["name"].startswith("2D oil: E_D(t_f) between N = 50 and 75") for c in checks):
        res["text"].append("2D oil `E_D(t_f)` between `N = 50` and `75` (tolerance 3%): **not run yet** "
                           "(`validation-long`).")
    # Runs that have not reached 2 T would only crowd the legends (they are in the table); one
    # figure per form of div(rho du), the default's first.
    plotted = [p for p in plotted if p[1][-1] >= 2.0] or plotted
    variant = lambda rid: rid.endswith("_difference") or rid != "oil_N22" and re.fullmatch(C0_RUNS, rid)
    for name, runs in (("paper_2d.png", [p for p in plotted if not variant(p[0])]),
                       ("paper_2d_difference.png", [p for p in plotted if p[0].endswith("_difference")]),
                       ("paper_2d_c0.png", [p for p in plotted if re.fullmatch(C0_RUNS, p[0])]
                        if any("_c0_" in p[0] for p in plotted) else [])):
        if runs:
            res["figures"].append(figure_2d(runs, figdir, name))
    return res


def figure_2d(plotted, figdir, name):
    """E_D, W_ext^dyn and the components of the longest run; closure residual; vertical load."""
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(16, 4))
    colours = draw_budget(a1, a2, plotted)
    for rid, tt, ts, dE in plotted:
        # The pressure noise of a weakly compressible liquid hides the load: mean over bins of T/50.
        edges = np.arange(0.0, tt[-1] + 0.02, 0.02)
        k = np.digitize(tt, edges)
        counts = np.bincount(k, minlength=len(edges) + 1)
        means = np.bincount(k, weights=ts["F_z_dyn"], minlength=len(edges) + 1)
        ok = counts > 0
        a3.plot((np.arange(len(counts)) - 0.5)[ok] * 0.02, means[ok] / counts[ok], lw=0.7, color=colours[rid], label=rid)
    rid, tt, ts, dE = max(plotted, key=lambda p: p[1][-1])  # the components of the longest run
    for key, label, ls in (("E_D_V", "viscous", ":"), ("E_D_turb", "sub-grid", "-."), ("E_D_delta", "diffusion", (0, (1, 3))),
                           ("E_D_shift", "shifting", (0, (5, 2)))):
        a1.plot(tt, ts[key] / dE, ls=ls, lw=0.9, color="0.4", label=f"{label}, {rid}")  # told apart by style
    label_axes((a1, "/ dE"), (a2, "closure residual / dE"), (a3, "F_z^dyn (N/m), eq. (17), mean over T/50"))
    return savefig(fig, figdir, name)


def post_paper_3d(folders, figdir, quick=False):
    """The 3D runs, and 2D against 3D at equal N: E_D / dE of both at the last time both reached."""
    res = dict(tables=[], checks=[], figures=[], text=[])
    rows, finals, plotted = paper_runs(folders)
    res["tables"].append(dict(header=PAPER_HEADER, rows=rows))
    compare, pairs = [], []
    for rid, (rd, e, partial) in finals.items():
        fl, n = rid.split("_N")
        two_d = os.path.join(os.path.dirname(os.path.dirname(rd.folder)), "paper_2d_short", f"{fl}_N{n}")
        if not run_archive.has_series(two_d):
            compare.append([rid, "no 2D run at this N yet", "", "", ""])
            continue
        r2 = RunData(two_d)
        T = 1.0 / rd.case["motion"]["frequency"]
        t = min(rd.ts["time"][-1], r2.ts["time"][-1])
        at = lambda r: float(np.interp(t, r.ts["time"], r.ts["E_D"])) / float(r.derived["dE"])
        e3, e2 = at(rd), at(r2)
        # Before 1.2 T the liquid barely moves: E_D is round-off, its ratio meaningless.
        ratio = f"{100 * (e3 / e2 - 1):+.1f}%" if e2 and t >= 1.2 * T else "— (before 1.2 T)"
        compare.append([rid, f"{t / T:.2f}", fmt(e2, ".3f"), fmt(e3, ".3f"), ratio])
        pairs.append((rid, rd, r2, T))
    if compare:
        res["tables"].append(dict(header=["3D run", "t / T (both reached)", "E_D / dE, 2D", "E_D / dE, 3D", "3D against 2D"],
                                  rows=compare))
    if (table := shifting_channels(finals)):
        res["tables"].append(table)
    if (table := closure_origin([(rid, rd, rd.ts["time"][-1]) for rid, (rd, e, partial) in finals.items()] +
                                [(f"{rid}, 2D", r2, rd.ts["time"][-1]) for rid, rd, r2, T in pairs])):
        res["tables"].append(table)
    if plotted:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
        colours = draw_budget(a1, a2, plotted, tag="3D ")
        for rid, rd, r2, T in pairs:  # 2D up to the 3D run's t_f (5.25 T), not its own 26 T; its 3D partner's colour
            k = r2.ts["time"] <= rd.case.get("end_time", np.inf)
            a1.plot(r2.ts["time"][k] / T, r2.ts["E_D"][k] / float(r2.derived["dE"]), ":", color=colours[rid],
                    label=f"E_D, 2D {rid}")
        label_axes((a1, "/ dE"), (a2, "closure residual / dE"))
        res["figures"].append(savefig(fig, figdir, "paper_3d.png"))
    return res


def mu_ratio_stats(ratio, mass):
    """Statistics of mu^T/mu over the particles of one snapshot: percentiles (numpy's linear
    interpolation), the shares below the paper's thresholds 0.5 and 5 (figure 14) and the
    mass-weighted mean (the share of the liquid, not of the particles, which differ in mass)."""
    r, m = np.asarray(ratio, float), np.asarray(mass, float)
    p50, p90, p99 = np.percentile(r, [50, 90, 99])
    return dict(n=r.size, median=p50, p90=p90, p99=p99, max=float(r.max()), below_05=float(np.mean(r < 0.5)),
                below_5=float(np.mean(r < 5)), mass_mean=float(np.sum(m * r) / np.sum(m)))


def sibling_runs(folders, spec):
    """Run folders of other cases next to these ones: (id, folder or "partial:" folder) for each
    (case, run id) of spec that has a time series; "partial:" unless its summary says completed."""
    known = [f.removeprefix("partial:") for _, f in folders if f]
    if not known:
        return []
    root = os.path.dirname(os.path.dirname(known[0]))
    out = []
    for case, rid in spec:
        f = os.path.join(root, case, rid)
        if run_archive.has_series(f):
            done = run_summary.completed(f)
            out.append((f"{rid} ({case})", f if done else "partial:" + f))
    return out


def post_paper_2d_mu(folders, figdir, quick=False):
    res = dict(tables=[], checks=[], figures=[], text=[])
    runs, stats, latest = [], [], {}  # latest: the last of MU_TIMES that the run reached
    # The paper's full runs, where they exist, give the statistics at their resolution too (table only).
    own = {rid for rid, _ in folders}
    folders = list(folders) + sibling_runs(folders, [("paper_2d_short", f"{fl}_N{n}") for n in (22, 33, 50, 75)
                                                     for fl in ("oil", "water")] + [("paper_3d", f"{fl}_N22") for fl in ("oil", "water")])
    for rid, folder in folders:
        if folder is None:
            runs.append([rid, "not run yet"] + [""] * 6)
            continue
        rd = RunData(folder.removeprefix("partial:"))
        partial = folder.startswith("partial:") and not finished(rd)
        T = 1.0 / rd.case["motion"]["frequency"]
        ts = rd.ts
        if rid not in own and ts["time"][-1] < (MU_TIMES[0] - 0.05) * T:
            continue  # another case's run that has not reached the first time yet: nothing to show
        c = cost(rd)
        status = rd.summary.get("status", "stopped")  # "failed at step ...", or no summary: interrupted
        t_end = f"{ts['time'][-1] / T:.2f}" + (f" (**incomplete**: {status}; of {rd.case['end_time'] / T:.2f})" if partial else "")
        # E_D and the closure residual say whether the state at these times is still physical.
        runs.append([rid, f"{rd.N} ({rd.n})", t_end, str(int(ts["step"][-1])), f"{extreme(rd, 'dt', 'min'):.2g}",
                     fmt(ts["E_D_norm"][-1], ".3g"), f"{extreme(rd, 'closure_rel', 'absmax'):.3g}",
                     f"{fmt(c['wall'], '.0f')} / {fmt(c['rate'], '.3g')}"])
        for tT in MU_TIMES:
            snap = rd.snapshot_near(tT * T, ("muT_over_mu", "mass", "position"))
            # A snapshot more than T/20 away is another phase of the motion: not this time.
            if snap is None or abs(snap[0] / T - tT) > 0.05:
                stats.append([rid, f"{tT:g}", "not reached"] + [""] * 8)
                continue
            t, f = snap
            st = mu_ratio_stats(f["muT_over_mu"], f["mass"])
            stats.append([rid, f"{tT:g}", f"{t / T:.3f}", str(st["n"])] +
                         [fmt(st[k], ".3g") for k in ("median", "p90", "p99", "max")] +
                         [f"{100 * st['below_05']:.1f}", f"{100 * st['below_5']:.1f}", fmt(st["mass_mean"], ".3g")])
            latest[rid] = (rd, t / T, st, f, f" (run incomplete: {ts['time'][-1] / T:.2f} T)" if partial else "")
    res["tables"].append(dict(header=["run", "N (particles)", "t_end / T", "steps", "smallest dt [s]",
                                      "E_D(t_end) [dE]", "largest closure residual [dE]", COST_HEADER],
                              rows=runs))
    res["tables"].append(dict(header=["run", "t / T", "snapshot t / T", "particles", "median mu^T/mu", "90th percentile",
                                      "99th percentile", "max", "share < 0.5 [%]", "share < 5 [%]",
                                      "mass-weighted mean"], rows=stats))
    paper = dict(oil="< 0.5 almost everywhere at the finer resolution; does not exceed 5 at the coarser one",
                 water="~ 30 at the finest resolution (N = 75); larger at the coarser one")
    rows = []
    for rid, (rd, tT, st, *_) in latest.items():
        fl = rd.case["fluid"]["preset"]
        when = "" if abs(tT - MU_TIMES[-1]) < 0.05 else f"**{MU_TIMES[-1]:g} T not reached**; at {tT:.2f} T: "
        rows.append([fl, f"{rd.N} ({rd.case.get('dim', 2)}D)", paper.get(fl, "—"),
                     when + f"median {st['median']:.3g}, 90th percentile {st['p90']:.3g}, max {st['max']:.3g}; "
                     f"{percent_share(st['below_05'])} of the particles < 0.5, {percent_share(st['below_5'])} < 5; "
                     f"mass-weighted mean {st['mass_mean']:.3g}"])
    latest = {rid: v for rid, v in latest.items() if rid in own}  # the figure: this case's own runs
    if rows:
        res["tables"].append(dict(header=["fluid", "N (here)", "paper, figure 14 (3D, t = 5.2 T)",
                                          "here (t = 5.2 T, else the latest of 2, 4 T reached)"], rows=rows))
    if latest:
        fig, axes = plt.subplots(1, len(latest), figsize=(5 * len(latest) + 1, 3), squeeze=False, layout="constrained")
        drawn = []
        for ax, (rid, (rd, tT, st, f, note)) in zip(axes[0], latest.items()):
            L, D = rd.case["tank"]["length"], rd.case["tank"]["height"]
            ax.set_xlim(-0.05 * L, 1.05 * L)
            ax.set_ylim(-0.05 * D, 1.05 * D)
            ax.set_aspect("equal")
            ax.add_patch(plt.Rectangle((0, 0), L, D, fill=False, color="k", lw=0.8))
            # mu^T = 0 where D = 0 (log of 0): floored at 1e-3, below the colour range.
            sc = ax.scatter(f["position"][:, 0], f["position"][:, 2], marker="s", lw=0, cmap="viridis",
                            c=np.log10(np.maximum(f["muT_over_mu"], 1e-3)), vmin=-2, vmax=3)
            ax.set_title(f"{rid}: t = {tT:.2f} T{note}, median mu^T/mu = {st['median']:.2g}", fontsize=9)
            ax.set_xlabel("x [m] (tank frame)")
            ax.set_ylabel("z [m]")
            drawn.append((ax, sc, rd.dr / (1.1 * L)))
        fig.colorbar(sc, ax=axes[0].tolist(), label="log10(mu^T / mu)", extend="both")
        # Markers one particle spacing wide, in points^2, once the layout has fixed the axes' width.
        fig.canvas.draw()
        for ax, sc, share in drawn:
            sc.set_sizes([(0.9 * share * ax.get_window_extent().width * 72 / fig.dpi) ** 2])
        res["figures"].append(savefig(fig, figdir, "paper_2d_mu.png", tight=False))
    return res


# `partial`: an interrupted run is post-processed up to where it got.
SUITE = {
    "paper_2d_short": dict(
        title="The paper's 2D case, short and long",
        runs=[R("oil_N22_3T", "cases/paper/oil_2d_N22.toml", T3)] + [
            R(f"{fl}_N{n}", f"cases/paper/{fl}_2d_N{n}.toml", [], label="validation-long")
            for n in (22, 33) for fl in ("oil", "water")] + [  # coarse first: each level for both fluids
            # The difference form of div(rho du) in the ALE continuity (docs/notes/shifting_source.md).
            R(f"{fl}_N{n}_difference", f"cases/paper/{fl}_2d_N{n}.toml", ['scheme.ale_divergence="difference"'],
              label="validation-long") for fl, n in (("oil", 22), ("water", 22), ("oil", 33))] + [
            # Twice the paper's sound speed: eq. (4) is not kept at the impacts with c0 = 40 m/s
            # (the wc_ratio column); how much of the dissipation depends on c0.
            R(f"oil_N22_c0_{C0_HIGH:g}", "cases/paper/oil_2d_N22.toml", [f"scheme.c0={C0_HIGH:g}"], label="validation-long"),
            # The paper's c0 with 10% smaller diffusion-bound steps: the flow is chaotic past ~3 T,
            # so this sizes the spread of the t_f values the c0 run is compared against.
            R("oil_N22_spread", "cases/paper/oil_2d_N22.toml", ["scheme.cfl_diffusion=0.45"], label="validation-long")] + [
            # The step with the paper's free-surface shifting (issue 51): eq. (10) alone and the
            # diffusion bound at 0.75, against the default 0.5, to t_f.
            R(f"{fl}_N22_{tag}", f"cases/paper/{fl}_2d_N22.toml", [f"scheme.cfl_diffusion={c}"], label="validation-long")
            for tag, c in (("eq10", "0"), ("cfl075", "0.75")) for fl in ("water", "oil")] + [
            R(f"{fl}_N{n}", f"cases/paper/{fl}_2d_N{n}.toml", [], label="validation-long")
            for n in (50, 75) for fl in ("oil", "water")],
        quick=[R("oil_N22_3T", "cases/paper/oil_2d_N22.toml", T3)],
        partial=True, post=post_paper_2d),
    "paper_2d_mu": dict(
        title="The paper's 2D case: sub-grid to molecular viscosity mu^T/mu (figure 14)",
        runs=[R(f"{fl}_N{n}", f"cases/paper/{fl}_2d_N22.toml", [f"resolution.N={n}"] + MU_SETS) for fl, n in MU_N.items()],
        quick=[], partial=True, post=post_paper_2d_mu),
    # Days on a 2-core machine (sloshsph info: 3D N = 22 to 5.25 T needs at least 3.2 h on 2 threads):
    # validation-long, resumed from checkpoints; an unfinished run is reported up to where it got.
    "paper_3d": dict(
        title="The paper's case in 3D, and 2D against 3D at equal N",
        runs=[R(f"{fl}_N22", f"cases/paper/{fl}_3d_N22.toml", [f"end_time={5.25 * T_PAPER:.5f}"], label="validation-long")
              for fl in ("oil", "water")]
        # The first 3D convergence step (issue 51): 240 268 particles, about 19 core-hours.
        + [R("oil_N33", "cases/paper/oil_3d_N33.toml", [f"end_time={5.25 * T_PAPER:.5f}"], label="validation-long")],
        quick=[], partial=True, post=post_paper_3d),
}
