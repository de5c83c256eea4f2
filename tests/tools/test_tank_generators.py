#!/usr/bin/python3
"""Tests of the case generators tools/vertical_cylinder_stl.py and tools/spin_up_table.py: the
cylinder's mesh is closed (every edge shared by two facets in opposite directions), its normals
point outwards, its volume (divergence theorem) is the inscribed polygon's area times the height;
the spin-up table's yaw is 0 at t = 0, its rate reaches Omega at the end of the ramp and stays.
Usage: test_tank_generators.py REPO"""
import math
import os
import sys
import tempfile
from collections import Counter

import numpy as np

repo = sys.argv[1]
sys.path.insert(0, os.path.join(repo, "tools"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402
import spin_up_table  # noqa: E402
import vertical_cylinder_stl  # noqa: E402

with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "c.stl")
    R, H, n, cx, cy = 0.5, 1.0, 12, 0.5, 0.4
    vertical_cylinder_stl.main([out, "--centre", str(cx), str(cy), "--radius", str(R), "--height", str(H),
                                "--sides", str(n)])
    tris, normals = [], []
    with open(out) as f:
        for line in f:
            w = line.split()
            if w[:2] == ["facet", "normal"]:
                normals.append(np.array([float(x) for x in w[2:]]))
                tris.append([])
            elif w and w[0] == "vertex":
                tris[-1].append(tuple(round(float(x), 9) for x in w[1:]))
    check(len(tris) == 4 * n, f"{len(tris)} facets, 4 per side")
    edges = Counter()
    for t in tris:
        for k in range(3):
            edges[(t[k], t[(k + 1) % 3])] += 1
    check(all(edges[(b, a)] == c for (a, b), c in edges.items()), "every edge shared in opposite directions")
    volume, agree = 0.0, True
    for t, nrm in zip(tris, normals):
        a, b, c = (np.array(v) for v in t)
        cross = np.cross(b - a, c - a)
        agree = agree and np.dot(cross, nrm) > 0  # the vertex order and the normal agree
        volume += np.dot(a, cross) / 6
    check(agree, "each facet's normal follows its vertex order")
    want = 0.5 * n * R * R * math.sin(2 * math.pi / n) * H
    check(abs(volume - want) < 1e-9, f"volume {volume} (inscribed polygon x H: {want}), positive: normals outward")

    csv = os.path.join(tmp, "yaw.csv")
    omega, ramp, end = 1.0, 5.0, 8.0
    spin_up_table.main([csv, "--rate", str(omega), "--ramp", str(ramp), "--end", str(end)])
    d = np.genfromtxt(csv, delimiter=",", names=True, skip_header=1)  # the first line is a comment
    rate = np.gradient(np.radians(d["yaw"]), d["time"])
    h = 1e-4  # the rate and the acceleration start from zero: yaw ~ t^4
    check(d["yaw"][0] == 0 and spin_up_table.yaw(h, omega, ramp) / h < 1e-12, "at rest at t = 0")
    check(np.all(np.diff(rate) >= -1e-9), "the rate never falls")
    after = d["time"] >= ramp + 0.05
    check(np.max(np.abs(rate[after] - omega)) < 1e-6, f"steady at Omega after the ramp ({np.max(np.abs(rate[after] - omega))})")
    check(abs(np.radians(d["yaw"][-1]) - omega * (end - ramp / 2)) < 1e-9, "the angle at the end: Omega (T_end - T_ramp / 2)")
finish()
