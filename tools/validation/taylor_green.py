"""The Taylor-Green vortex: its case file, the decay against the analytic rate, and its check."""
import math
import os

import matplotlib.pyplot as plt
import numpy as np

from validation.common import REPO, read_meta, RunData, COST_HEADER, cost, fmt, savefig, R


TG = "cases/validation/taylor_green.toml"


def post_taylor_green(folders, figdir, quick=False):
    res = dict(tables=[], checks=[], figures=[], text=[])
    if not os.path.exists(os.path.join(REPO, TG)):
        res["text"].append(f"**not available yet**: `{TG}` does not exist (it needs periodic boundaries).")
        return res
    meta = read_meta(os.path.join(REPO, TG))
    L, U, Re = meta["L"], meta["U"], meta["Re"]
    ref = math.exp(-16 * math.pi ** 2 / Re)
    tol = meta.get("tolerance", 0.03)
    rows, curves = [], []
    for rid, folder in folders:
        if folder is None:
            rows.append([rid, "not run yet", "", "", "", ""])
            continue
        rd = RunData(folder)
        ts = rd.ts
        tstar = ts["time"] * U / L
        ek = ts["E_K"] / ts["E_K"][0]
        v = float(np.interp(1.0, tstar, ek)) if tstar[-1] >= 1.0 - 1e-9 else float("nan")
        c = cost(rd)
        rows.append([rid, f"{rd.N} ({rd.n})", fmt(v), fmt(ref), f"{100 * (v / ref - 1):+.1f}%",
                     f"{fmt(c['wall'], '.0f')} s / {fmt(c['rate'], '.3g')}"])
        curves.append((rd.N, tstar, ek, v))
    res["tables"].append(dict(header=["run", "N (particles)", "E_K(1)/E_K(0)", "exp(-16 pi^2 / Re)", "error",
                                      COST_HEADER], rows=rows))
    if curves:
        v = curves[-1][3]
        res["checks"].append(dict(name="E_K(t U/L = 1) / E_K(0)", measured=fmt(v), reference=fmt(ref),
                                  error=f"{100 * (v / ref - 1):+.1f}%", tolerance=f"{100 * tol:.0f}%",
                                  passed=bool(math.isfinite(v) and abs(v / ref - 1) <= tol)))
        fig, ax = plt.subplots(figsize=(6, 4))
        for N, ts_, ek, _ in curves:
            ax.semilogy(ts_, ek, label=f"N = {N}")
        ax.semilogy(curves[0][1], np.exp(-16 * math.pi ** 2 * curves[0][1] / Re), "k--", label="exp(-16 pi^2 t / Re)")
        ax.set_xlabel("t U / L")
        ax.set_ylabel("E_K / E_K(0)")
        ax.legend(fontsize=8)
        res["figures"].append(savefig(fig, figdir, "taylor_green.png"))
    return res


SUITE = {"taylor_green": dict(
    title="Taylor-Green vortex (2D periodic box, Re = 100)",
    runs=[R(f"N{n}", TG, [f"resolution.N={n}"]) for n in (50, 100, 150)],
    quick=[R("quick_N150", TG, ["resolution.N=150"])],
    optional=TG, post=post_taylor_green)}
