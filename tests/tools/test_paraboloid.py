#!/usr/bin/python3
"""Tests of tools/paraboloid.py on a synthetic run: particles on a lattice under the surface
z = z0 + k r^2 of a box spun at Omega, with k = 1.1 Omega^2 / (2 g), give back the ratio 1.1, and a
snapshot before the spin is reported as not spinning. Usage: test_paraboloid.py REPO"""
import math
import os
import sys
import tempfile

import h5py
import numpy as np

repo = sys.argv[1]
sys.path.insert(0, os.path.join(repo, "tools"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402
import paraboloid  # noqa: E402

with tempfile.TemporaryDirectory() as run:
    g, omega, dr, L = 1.0, 0.6, 0.02, 1.0
    with open(os.path.join(run, "case.toml"), "w") as f:
        f.write('[motion]\npivot = [0.5, 0.5, 0.0]\n[scheme]\ngravity = 1.0\n')
    with open(os.path.join(run, "derived.toml"), "w") as f:
        f.write(f"dr = {dr}\n")
    t = np.linspace(0, 10, 101)
    yaw = np.degrees(np.where(t < 1, 0.0, omega * (t - 1)))  # spinning from t = 1 s
    with open(os.path.join(run, "timeseries.csv"), "w") as f:
        f.write("time,yaw\n")
        for a, b in zip(t, yaw):
            f.write(f"{a!r},{b!r}\n")
    os.makedirs(os.path.join(run, "snapshots"))
    k = 1.1 * omega ** 2 / (2 * g)
    c = (np.arange(int(L / dr)) + 0.5) * dr
    pts = []
    for x in c:
        for y in c:
            top = 0.4 + k * ((x - 0.5) ** 2 + (y - 0.5) ** 2)
            for z in np.arange(0.5 * dr, top, dr):
                pts.append((x, y, z))
            pts.append((x, y, top))  # the highest particle of the column on the surface
    pts = np.array(pts)
    for i, time in enumerate((0.5, 8.0)):
        with h5py.File(os.path.join(run, "snapshots", f"snap_{i:06d}.h5"), "w") as f:
            f.create_dataset("position", data=pts)
            f.attrs["time"] = time
    rows = paraboloid.fit(run, last=2)
    check(len(rows) == 2, f"two snapshots fitted: {rows}")
    check(rows[0][3] is None, f"not spinning at t = 0.5 s: {rows[0]}")
    name, time, om, ratio, worst, rms = rows[1]
    check(abs(om - omega) < 1e-6, f"Omega from the yaw column: {om}")
    check(abs(ratio - 1.1) < 1e-9, f"curvature ratio 1.1: {ratio}")
    # About the theory's paraboloid (k / 1.1) the residual is the 10% excess of the depth, centred.
    check(0.04 < worst < 0.1 and rms < worst, f"residual of a 10% steeper surface: max {worst}, rms {rms}")
finish()
