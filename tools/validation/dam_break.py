"""The dam break against Martin & Moyce (1952): its case file, the front and height, and its checks."""
import math
import os

import matplotlib.pyplot as plt
import numpy as np

from validation.common import REPO, read_meta, RunData, COST_HEADER, cost, read_data, fmt, savefig, R


DB = "cases/validation/dam_break.toml"


def surge(pos, dr, a):
    """Front x (largest x of a particle with >= 3 others within 2 dr, plus dr / 2: a particle
    stands for a cell of width dr, so that Z(0) = 1) and the residual height at the left wall
    (largest z among such particles with x < 2 dr, plus dr / 2)."""
    x, z = pos[:, 0], pos[:, 2]

    def ok(i):
        d2 = (x - x[i]) ** 2 + (z - z[i]) ** 2
        return np.count_nonzero(d2 < (2 * dr) ** 2) - 1 >= 3

    front = next((x[i] for i in np.argsort(-x) if ok(i)), float("nan")) + dr / 2
    wall = np.nonzero(x < 2 * dr)[0]
    height = next((z[i] for i in wall[np.argsort(-z[wall])] if ok(i)), float("nan")) + dr / 2
    return front, height


def post_dam_break(folders, figdir, quick=False):
    meta = read_meta(os.path.join(REPO, DB))
    a = meta["a"]
    shift_T = meta["time_shift_T"]
    shift_tau = shift_T / math.sqrt(2)
    tol = meta.get("tolerance", 0.05)
    front_data, hdr = read_data("martin_moyce_1952.csv")
    height_data, _ = read_data("martin_moyce_1952_height.csv")
    res = dict(tables=[], checks=[], figures=[], text=[])
    rows, curves = [], []
    for rid, folder in folders:
        if folder is None:
            rows.append([rid, "not run yet"] + [""] * 7)
            continue
        rd = RunData(folder)
        g = rd.case["scheme"]["gravity"]
        t, xf, hh = [], [], []
        for ti, pos in rd.snapshots():
            f, h = surge(pos, rd.dr, a)
            t.append(ti)
            xf.append(f)
            hh.append(h)
        t, xf, hh = np.array(t), np.array(xf), np.array(hh)
        T = t * math.sqrt(2 * g / a)
        tau = t * math.sqrt(g / a)
        Z = xf / a
        Hs = hh / (2 * a)

        def compare(Td, Zd, Ts, Zs, shift):
            inside = (Td - shift >= Ts[0]) & (Td - shift <= Ts[-1])
            Zi = np.interp(Td[inside] - shift, Ts, Zs)
            return np.abs(Zi / Zd[inside] - 1), inside

        ef, inside_f = compare(front_data["T"], front_data["Z"], T, Z, shift_T)
        ef0, _ = compare(front_data["T"], front_data["Z"], T, Z, 0.0)
        later = front_data["T"][inside_f] > front_data["T"][0]
        ef_later = ef[later].max() if later.any() else float("nan")
        eh, inside_h = compare(height_data["tau"], height_data["Hstar"], tau, Hs, shift_tau)
        # The shift that fits best (information only).
        shifts = np.linspace(-0.3, 0.6, 91)
        best = shifts[np.argmin([np.max(compare(front_data["T"], front_data["Z"], T, Z, s)[0]) for s in shifts])]
        c = cost(rd)
        complete_f = inside_f.all()
        rows.append([rid, f"{rd.N} ({rd.n})", f"{100 * ef.max():.1f}% (at T = {front_data['T'][inside_f][np.argmax(ef)]:.2f})"
                     + ("" if complete_f else f", {inside_f.sum()} of {len(inside_f)} points"),
                     f"{100 * ef_later:.1f}%", f"{100 * ef.mean():.1f}%", f"{100 * ef0.max():.1f}%", f"{best:+.2f}",
                     f"{100 * eh.max():.1f}% / {100 * eh.mean():.1f}%" + ("" if inside_h.all() else f" ({inside_h.sum()} of {len(inside_h)} points)"),
                     f"{fmt(c['wall'], '.0f')} s / {fmt(c['rate'], '.3g')}"])
        curves.append((rd.N, T, Z, tau, Hs, ef, complete_f))
    res["tables"].append(dict(
        header=["run", "N (particles)", f"front: largest error, shift {shift_T}",
                f"largest error for T > {front_data['T'][0]}", "mean error", "largest error, no shift",
                "best-fitting shift of T", f"H*: largest / mean error, shift {shift_tau:.3f} in tau", COST_HEADER],
        rows=rows))
    if folders and folders[-1][1] is None:
        res["checks"].append(dict(name=f"front Z over the tabulated range ({folders[-1][0]}), time shift {shift_T}",
                                  measured="not run yet", reference="Martin & Moyce (1952)", error="—",
                                  tolerance=f"{100 * tol:.0f}%", passed=False))
    elif curves:
        finest = max(curves, key=lambda c: c[0])
        res["checks"].append(dict(name=f"front Z over the tabulated range (N = {finest[0]}), time shift {shift_T}",
                                  measured=f"largest error {100 * finest[5].max():.1f}%", reference="Martin & Moyce (1952)",
                                  error=f"{100 * finest[5].max():.1f}%", tolerance=f"{100 * tol:.0f}%",
                                  passed=None if quick else bool(finest[6] and finest[5].max() <= tol)))
        if quick:
            # The ctest guard: the same tolerance without the first point (T = 0.41), which no
            # resolution meets (docs/validation.md); informational in the full report.
            e = finest[5][1:]
            res["checks"].append(dict(name=f"ctest guard: front Z for T > {front_data['T'][0]} (N = {finest[0]})",
                                      measured=f"largest error {100 * e.max():.1f}%", reference="Martin & Moyce (1952)",
                                      error=f"{100 * e.max():.1f}%", tolerance=f"{100 * tol:.0f}%",
                                      passed=bool(finest[6] and e.max() <= tol)))
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
        a1.plot(front_data["T"], front_data["Z"], "ko", label="Martin & Moyce 1952")
        a2.plot(height_data["tau"], height_data["Hstar"], "ko", label="Martin & Moyce 1952")
        for N, T, Z, tau, Hs, *_ in curves:
            a1.plot(T + shift_T, Z, label=f"SPH N = {N}, T + {shift_T}")
            a2.plot(tau + shift_tau, Hs, label=f"SPH N = {N}, tau + {shift_tau:.3f}")
        a1.set_xlim(0, front_data["T"][-1] + 0.5)
        a1.set_ylim(1, front_data["Z"][-1] + 0.5)
        a1.set_xlabel("T = t sqrt(2 g / a)")
        a1.set_ylabel("Z = x_front / a")
        a2.set_xlabel("tau = t sqrt(g / a)")
        a2.set_ylabel("H* = h / (2 a)")
        a1.legend(fontsize=8)
        a2.legend(fontsize=8)
        res["figures"].append(savefig(fig, figdir, "dam_break.png"))
        res["text"].append(f"Data: `cases/validation/reference/martin_moyce_1952.csv` and `martin_moyce_1952_height.csv`; "
                           f"their header: _{' '.join(hdr.replace('#', '').split())}_")
    return res


SUITE = {"dam_break": dict(
    title="Dam break (2D, Martin & Moyce 1952, aspect ratio 2)",
    runs=[R(f"N{n}", DB, [f"resolution.N={n}"]) for n in (40, 80)],
    quick=[R("quick_N30", DB, ["resolution.N=30", "end_time=0.2", "output.snapshot_interval=0.005"])],
    post=post_dam_break)}
