#!/usr/bin/python3
"""The paper's cases under the two free-surface rules of the shifting velocity (issue 51): per run,
E_D(t_end) and its split, the steps and the wall time, from the committed digests: the earlier rule
(results/validation_earlier_rule/) against the paper's (results/validation/). Prints a markdown
table (docs/notes/free_surface_shifting.md holds its output).

    /usr/bin/python3 tools/compare_rules.py
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_summary  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUNS = [("paper_2d_short", f"{fluid}_N{n}") for n in (22, 33, 50, 75) for fluid in ("oil", "water")]
RUNS += [("paper_3d", "oil_N22"), ("paper_3d", "water_N22")]


def row(folder):
    s = run_summary.read(folder)
    if "E_D total" not in s:
        return None
    dE = s["dE = rho0 g L W H 2A"] if "dE = rho0 g L W H 2A" in s else None
    if dE is None:  # summary.md of older runs: dE is its own row
        dE = next((v for k, v in s.items() if k.startswith("dE")), None)
    t = s.get("simulated time", float("nan"))
    parts = [s.get(k, float("nan")) / dE for k in
             ("E_D total", "E_D resolved viscous", "E_D sub-grid", "E_D density diffusion", "E_D shifting")]
    return dict(t=t, status=s.get("status", "?"), E_D=parts[0], split=parts[1:], steps=s.get("steps", float("nan")),
                wall=s.get("wall time", float("nan")), closure=s.get("largest closure residual", float("nan")))


def cell(r):
    if r is None:
        return "not run | | | |"
    v, t, d, sh = r["split"]
    done = "" if r["status"].startswith("completed") else f" (stopped at t = {r['t']:.3f} s)"
    return (f"{r['E_D']:.3f}{done} | {v:.3f} / {t:.3f} / {d:.3f} / {sh:.3f} | {r['steps']:.0f} | "
            f"{r['wall'] / 3600:.1f} h")


def main():
    print("| case | run | rule | `E_D` (dE) | viscous / sub-grid / diffusion / shifting (dE) | steps | wall time |")
    print("|---|---|---|---|---|---|---|")
    for case, run in RUNS:
        for rule, base in (("earlier", "results/validation_earlier_rule"), ("paper", "results/validation")):
            r = row(os.path.join(REPO, base, case, run))
            print(f"| {case} | {run} | {rule} | {cell(r)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
