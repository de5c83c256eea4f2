#!/usr/bin/python3
"""Tests of tools/plot.py on a tiny run: every figure is written as a valid PNG, several runs
share the axes, a folder that is not a run is refused. Usage: test_plot.py SLOSHSPH_BINARY REPO"""
import os
import subprocess
import sys
import tempfile

binary, repo = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(repo, "tools"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402
import plot  # noqa: E402

FIGURES = ["motion.png", "dissipation.png", "convergence.png", "force.png", "work.png", "closure.png", "slices.png"]


with tempfile.TemporaryDirectory() as tmp:
    runs = []
    for n in (10, 12):
        out = os.path.join(tmp, f"run{n}")
        subprocess.run([binary, "run", os.path.join(repo, "cases/test/paper_2d_lowres.toml"), "--max-steps", "40",
                        "--set", f"resolution.N={n}", "--set", "output.snapshot_interval=0.001", "-o", out],
                       check=True, stderr=subprocess.DEVNULL)
        runs.append(out)
    figs = os.path.join(tmp, "figs")
    check(plot.main(runs + ["-o", figs, "--time", "0.02"]) == 0, "plot.main returns 0")
    for f in FIGURES:
        path = os.path.join(figs, f)
        ok = os.path.exists(path) and open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n" and os.path.getsize(path) > 5000
        check(ok, f"{f} is a PNG")
    # Default output folder: <first run>/figures.
    check(plot.main([runs[0]]) == 0 and os.path.exists(os.path.join(runs[0], "figures", "force.png")), "default folder")
    try:
        plot.main([tmp])
        check(False, "a folder that is not a run is refused")
    except SystemExit as e:
        check("not a sloshsph run folder" in str(e), "refusal names the problem")

finish()
