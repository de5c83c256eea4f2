#!/usr/bin/python3
"""Tests of tools/damping.py and tools/sweep.py. damping: on a synthetic run whose tank follows a
damped oscillator with a known damping ratio and whose liquid dissipates a known energy per cycle,
both ratios come back. sweep: a 2-point grid of tiny runs gives one table and one plot, and a
second call skips the completed runs. Usage: test_damping.py SLOSHSPH_BINARY REPO"""
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

binary, repo = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(repo, "tools"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402
import damping  # noqa: E402
import sweep  # noqa: E402


with tempfile.TemporaryDirectory() as tmp:
    # A synthetic run: z = A_r - A e^{-zeta w t} cos(wd t) (zeta = 0.02), liquid power such that the
    # liquid dissipates 4 pi zeta_l E_osc per cycle with zeta_l = 0.005 (E_D proportional to the
    # integral of v^2, which is pi X^2 omega per cycle for a slowly decaying X).
    run = os.path.join(tmp, "synthetic")
    os.makedirs(run)
    f0, zeta, zl, A, M = 6.51, 0.02, 0.005, 0.05, 3.0
    w = 2 * math.pi * f0
    wd = w * math.sqrt(1 - zeta ** 2)
    t = np.linspace(0, 12 / f0, 60001)
    env = A * np.exp(-zeta * w * t)
    z = A - env * np.cos(wd * t)
    v = np.gradient(z, t)
    a = np.gradient(v, t)
    c_l = 2 * zl * M * w  # a dashpot dissipating 4 pi zl E_osc per cycle
    ED = np.concatenate([[0], np.cumsum(0.5 * (v[1:] ** 2 + v[:-1] ** 2) * np.diff(t))]) * c_l
    with open(os.path.join(run, "timeseries.csv"), "w") as f:
        f.write("time,step,z_tank,v_tank,a_tank,E_D\n")
        for k in range(len(t)):
            f.write(f"{t[k]!r},{k},{z[k]!r},{v[k]!r},{a[k]!r},{ED[k]!r}\n")
    with open(os.path.join(run, "case.toml"), "w") as f:
        f.write('name = "synthetic"\ndim = 2\n[motion]\nlaw = "table"\nfrequency = 6.51\n')
    with open(os.path.join(run, "derived.toml"), "w") as f:
        f.write(f"liquid_mass = {M / 10!r}\n")  # M = 10 x liquid mass (the default --mass-ratio)
    check(damping.main([run]) == 0, "damping.main returns 0")
    d = np.genfromtxt(os.path.join(run, "damping.csv"), delimiter=",", names=True)
    check(len(d) == 11, f"11 whole cycles (got {len(d)})")
    zd = d["zeta_decay"][:-1]
    check(np.all(np.abs(zd / zeta - 1) < 0.01), f"zeta_decay = {zeta} within 1% (got {zd.min():.5f}..{zd.max():.5f})")
    check(np.all(np.abs(d["zeta_liquid"] / zl - 1) < 0.03),
          f"zeta_liquid = {zl} within 3% (got {d['zeta_liquid'].min():.5f}..{d['zeta_liquid'].max():.5f})")
    peak = A * w * w / 9.81
    check(abs(d["peak_acc_g"][0] / peak - 1) < 0.1, "peak acceleration of the first cycle ~ A w^2")
    check(open(os.path.join(run, "damping.png"), "rb").read(8) == b"\x89PNG\r\n\x1a\n", "damping.png is a PNG")

    # The sweep: two amplitudes of a tiny spring_mass run (N = 8, 1.7 periods: one whole cycle).
    out = os.path.join(tmp, "sweep")
    grid = [os.path.join(repo, "cases/spring/oil_2d.toml"), "--amplitude", "0.03", "0.05", "--binary", binary,
            "-o", out, "--set", "resolution.N=8", "--set", "motion.t_release=0.0", "--set", "end_periods=1.7",
            "--set", "output.snapshot_interval=0", "-j", "2"]
    check(sweep.main(grid) == 0, "sweep.main returns 0")
    table = np.genfromtxt(os.path.join(out, "sweep.csv"), delimiter=",", names=True, dtype=None, encoding="utf-8")
    check(table.size >= 2 and set(np.atleast_1d(table["release_amplitude"])) == {0.03, 0.05},
          f"sweep.csv holds a cycle of each run (got {table.size} rows)")
    check(os.path.getsize(os.path.join(out, "sweep.png")) > 5000, "sweep.png written")
    stamp = os.path.getmtime(os.path.join(out, "A0.03_H0.03_oil", "timeseries.csv"))
    r = subprocess.run([sys.executable, os.path.join(repo, "tools/sweep.py")] + grid, capture_output=True, text=True)
    check(r.returncode == 0 and r.stdout.count("skip ") == 2, "a second sweep skips both completed runs")
    check(os.path.getmtime(os.path.join(out, "A0.03_H0.03_oil", "timeseries.csv")) == stamp, "and does not rerun them")
    # A point that did not finish (no summary: a run writes summary.md and summary.json at its end)
    # is run again over its results (run --overwrite).
    for name in ("summary.md", "summary.json"):
        os.remove(os.path.join(out, "A0.05_H0.03_oil", name))
    r = subprocess.run([sys.executable, os.path.join(repo, "tools/sweep.py")] + grid, capture_output=True, text=True)
    check(r.returncode == 0 and r.stdout.count("skip ") == 1 and "done " in r.stdout, f"an unfinished point is rerun: {r.stdout}")
    check(os.path.exists(os.path.join(out, "A0.05_H0.03_oil", "summary.json")), "and completes")

finish()
