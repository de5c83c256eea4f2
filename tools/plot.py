#!/usr/bin/python3
"""Figures like the paper's from one or several sloshsph run folders.

    /usr/bin/python3 tools/plot.py RUN [RUN ...] [-o FIGDIR] [--time T_OVER_PERIOD]

Reads only the documented outputs (timeseries.csv, case.toml, derived.toml, snapshots/) and
writes PNG files into FIGDIR (default: the first run's folder + /figures):

  motion.png       tank elevation z/L and acceleration a/g against t/T   (paper figs. 3-4)
  dissipation.png  dissipated energy by component / dE, and W_ext^dyn    (fig. 13)
  convergence.png  E_D/dE against t/T for every run, and E_D(t_f) over N (fig. 12; several runs)
  force.png        vertical force with the liquid weight removed / (M g) (fig. 16)
  work.png         dynamic work W_ext^dyn / dE                           (fig. 17)
  closure.png      closure residual / dE of the energy budget
  slices.png       pressure / (rho0 g H) and mu^T/mu in the snapshot nearest to --time
                   (2D: the plane; 3D: the slice y = W/2)                (figs. 10, 11, 14)

Several runs are drawn on the same axes (2D-3D or resolution comparisons). Needs Debian's
python3-numpy, python3-matplotlib and python3-h5py.
"""
import argparse
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


class Run:
    def __init__(self, folder):
        self.folder = folder
        with open(os.path.join(folder, "case.toml"), "rb") as f:
            self.case = tomllib.load(f)
        with open(os.path.join(folder, "derived.toml"), "rb") as f:
            self.derived = tomllib.load(f)
        self.ts = np.genfromtxt(os.path.join(folder, "timeseries.csv"), delimiter=",", names=True, comments="#")
        # A restarted run may repeat times: keep the last row of each step.
        _, last = np.unique(self.ts["step"][::-1], return_index=True)
        self.ts = self.ts[::-1][last]
        freq = self.case.get("motion", {}).get("frequency", 0.0)
        self.T = 1.0 / freq if self.case["motion"].get("law") in ("release", "table", "spring_mass") and freq > 0 else 1.0
        self.t_unit = "t/T" if self.T != 1.0 else "t [s]"
        self.dim = int(self.case["dim"])
        self.N = int(self.case["resolution"]["N"])
        self.label = f"{self.case['name']} ({self.dim}D, N={self.N})"
        self.dE = float(self.derived["dE"])
        self.M = float(self.derived["liquid_mass"])
        self.g = float(self.case.get("scheme", {}).get("gravity", 9.81))

    def t(self):
        return self.ts["time"] / self.T


def save(fig, folder, name):
    path = os.path.join(folder, name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print("wrote", path)
    return path


def plot_motion(runs, out):
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for r in runs:
        L = r.case["tank"]["length"]
        a1.plot(r.t(), r.ts["z_tank"] / L, label=r.label)
        a2.plot(r.t(), r.ts["a_tank"] / r.g, label=r.label)
    a1.set_ylabel("z_tank / L")
    a2.set_ylabel("a_tank / g")
    a2.set_xlabel(runs[0].t_unit)
    a1.legend(fontsize=7)
    return save(fig, out, "motion.png")


def plot_dissipation(runs, out):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    parts = [("E_D", "total", "-"), ("E_D_V", "resolved viscous", "--"), ("E_D_turb", "sub-grid", "-."),
             ("E_D_delta", "density diffusion", ":"), ("E_D_shift", "shifting", (0, (1, 3)))]
    for r in runs:
        for col, name, ls in parts:
            ax.plot(r.t(), r.ts[col] / r.dE, ls=ls, label=f"{name}, {r.label}" if len(runs) > 1 else name)
        ax.plot(r.t(), r.ts["W_ext_dyn"] / r.dE, color="k", lw=0.8, label="W_ext^dyn (eq. 18)")
    ax.set_xlabel(runs[0].t_unit)
    ax.set_ylabel("dissipated energy / dE")
    ax.legend(fontsize=7)
    return save(fig, out, "dissipation.png")


def plot_convergence(runs, out):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for r in runs:
        a1.plot(r.t(), r.ts["E_D"] / r.dE, label=r.label)
    a1.set_xlabel(runs[0].t_unit)
    a1.set_ylabel("E_D / dE")
    a1.legend(fontsize=7)
    for dim in sorted({r.dim for r in runs}):
        sel = sorted((r for r in runs if r.dim == dim), key=lambda r: r.N)
        a2.plot([r.N for r in sel], [r.ts["E_D"][-1] / r.dE for r in sel], "o-", label=f"{dim}D")
    a2.set_xlabel("N = H / dr")
    a2.set_ylabel("E_D(t_f) / dE")
    a2.legend(fontsize=7)
    return save(fig, out, "convergence.png")


def plot_series(runs, out, name, ylabel, value):
    """One time series per run on shared axes; value(run) gives the y values."""
    fig, ax = plt.subplots(figsize=(7, 4))
    for r in runs:
        ax.plot(r.t(), value(r), label=r.label)
    ax.set_xlabel(runs[0].t_unit)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    return save(fig, out, name)


def plot_force(runs, out):
    return plot_series(runs, out, "force.png", "(F_z + M g) / (M g)", lambda r: r.ts["F_z_no_weight"] / (r.M * r.g))


def plot_work(runs, out):
    return plot_series(runs, out, "work.png", "W_ext^dyn / dE", lambda r: r.ts["W_ext_dyn"] / r.dE)


def plot_closure(runs, out):
    return plot_series(runs, out, "closure.png", "closure residual / dE", lambda r: r.ts["closure_rel"])


def nearest_snapshot(run, t_over_T):
    folder = os.path.join(run.folder, "snapshots")
    files = sorted(f for f in os.listdir(folder) if f.startswith("snap_") and f.endswith(".h5")) if os.path.isdir(folder) else []
    best, best_dt = None, None
    for f in files:
        with h5py.File(os.path.join(folder, f), "r") as h:
            dt = abs(h.attrs["time"] / run.T - t_over_T)
        if best is None or dt < best_dt:
            best, best_dt = f, dt
    return os.path.join(folder, best) if best else None


def plot_slices(runs, out, t_over_T):
    fig, axes = plt.subplots(len(runs), 2, figsize=(10, 3.2 * len(runs)), squeeze=False)
    for row, r in zip(axes, runs):
        snap = nearest_snapshot(r, t_over_T)
        if snap is None:
            for a in row:
                a.set_axis_off()
                a.text(0.5, 0.5, "no snapshot", ha="center")
            continue
        with h5py.File(snap, "r") as h:
            x = h["position"][:]
            p = h["pressure"][:]
            mut = h["muT_over_mu"][:]
            t = h.attrs["time"]
        if r.dim == 3:
            dr = float(r.derived["dr"])
            keep = np.abs(x[:, 1] - r.case["tank"]["width"] / 2) < dr
            x, p, mut = x[keep], p[keep], mut[keep]
        rho0 = r.case["fluid"]["rho0"]
        H = r.case["fill"]["height"]
        s = max(1.0, 4000.0 / max(len(p), 1))
        for a, v, name in ((row[0], p / (rho0 * r.g * H), "p / (rho0 g H)"), (row[1], mut, "mu^T / mu")):
            sc = a.scatter(x[:, 0], x[:, 2], c=v, s=s, cmap="viridis")
            a.set_aspect("equal")
            a.set_xlim(0, r.case["tank"]["length"])
            a.set_ylim(0, r.case["tank"]["height"])
            a.set_title(f"{r.label}, t = {t / r.T:.2f} T: {name}", fontsize=8)
            fig.colorbar(sc, ax=a, shrink=0.8)
    return save(fig, out, "slices.png")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run output folders")
    ap.add_argument("-o", "--output", help="folder for the PNG files (default: <first run>/figures)")
    ap.add_argument("--time", type=float, default=1.0, help="snapshot time for slices.png, in periods T (default 1)")
    args = ap.parse_args(argv)
    for folder in args.runs:
        for f in ("timeseries.csv", "case.toml", "derived.toml"):
            if not os.path.exists(os.path.join(folder, f)):
                sys.exit(f"error: {folder} is not a sloshsph run folder ({f} missing)")
    runs = [Run(f) for f in args.runs]
    out = args.output or os.path.join(args.runs[0], "figures")
    os.makedirs(out, exist_ok=True)
    plot_motion(runs, out)
    plot_dissipation(runs, out)
    plot_convergence(runs, out)
    plot_force(runs, out)
    plot_work(runs, out)
    plot_closure(runs, out)
    plot_slices(runs, out, args.time)
    return 0


if __name__ == "__main__":
    sys.exit(main())
