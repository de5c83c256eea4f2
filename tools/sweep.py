#!/usr/bin/python3
"""Map the damping over a grid of conditions: release amplitude x fill level x liquid.

    /usr/bin/python3 tools/sweep.py CASE [--amplitude A ...] [--fill H ...] [--liquid oil water ...]
        [--set key=value ...] [-j JOBS] [-o OUTDIR] [--binary build/sloshsph] [--mass-ratio R]

Runs `sloshsph run CASE` once per grid point, with the existing `--set` overrides:

  motion.amplitude = A                     (m)
  fill.height = H, resolution.N = round(N0 H / H0)   (m; dr of the case kept, N >= 4)
  fluid.preset = oil|water, walls.type = no_slip for oil, free_slip for water (the paper's choice)

plus the extra --set overrides given here (e.g. --set end_periods=6). At most JOBS runs (default 2)
go at once, each with --threads 1. A run whose folder OUTDIR/<point>/summary.md says
"status: completed" is skipped, so an interrupted sweep continues where it stopped; any other
point is run again from its start (`--overwrite`: the unfinished run's results are replaced). Then
tools/damping.py's per-cycle damping of every run goes into OUTDIR/sweep.csv (one row per run and
cycle, with the grid parameters release_amplitude, fill_height, liquid first) and one plot, OUTDIR/sweep.png: zeta_liquid against the
peak acceleration, one curve per run. A failed run is reported and left out of the table; the exit
status is then 1.
"""
import argparse
import concurrent.futures
import itertools
import os
import subprocess
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import damping  # noqa: E402
import run_summary  # noqa: E402

WALLS = {"oil": "no_slip", "water": "free_slip"}


def point_name(A, H, liquid):
    return f"A{A:g}_H{H:g}_{liquid}"




def run_point(binary, case, folder, overrides):
    cmd = [binary, "run", case, "--threads", "1", "--overwrite", "-o", folder]
    for o in overrides:
        cmd += ["--set", o]
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "sweep.log"), "w") as log:
        rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
    return rc


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", help="TOML case file (usually a spring_mass case, e.g. cases/spring/oil_2d.toml)")
    ap.add_argument("--amplitude", type=float, nargs="+", help="motion.amplitude values, m (default: the case's)")
    ap.add_argument("--fill", type=float, nargs="+", help="fill.height values, m (default: the case's)")
    ap.add_argument("--liquid", nargs="+", choices=sorted(WALLS), help="fluid presets (default: the case's)")
    ap.add_argument("--set", dest="sets", action="append", default=[], help="extra override for every run")
    ap.add_argument("-j", "--jobs", type=int, default=2, help="runs at once (default 2)")
    ap.add_argument("-o", "--output", default="runs/sweep", help="sweep folder (default runs/sweep)")
    ap.add_argument("--binary", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build",
                                                      "sloshsph"), help="the sloshsph executable")
    ap.add_argument("--mass-ratio", type=float, default=10.0, help="as in tools/damping.py, for imposed laws")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        raise SystemExit("--jobs must be >= 1")
    with open(args.case, "rb") as f:
        case = tomllib.load(f)
    H0, N0 = float(case["fill"]["height"]), int(case["resolution"]["N"])
    amplitudes = args.amplitude or [float(case.get("motion", {}).get("amplitude", 0.057))]
    fills = args.fill or [H0]
    liquids = args.liquid or [case.get("fluid", {}).get("preset", "oil")]

    points = []
    for A, H, liquid in itertools.product(amplitudes, fills, liquids):
        folder = os.path.join(args.output, point_name(A, H, liquid))
        overrides = [f"motion.amplitude={A!r}", f"fill.height={H!r}", f"resolution.N={max(4, round(N0 * H / H0))}",
                     f'fluid.preset="{liquid}"', f'walls.type="{WALLS[liquid]}"'] + args.sets
        points.append(({"release_amplitude": A, "fill_height": H, "liquid": liquid}, folder, overrides))

    todo = [p for p in points if not run_summary.completed(p[1])]
    for params, folder, _ in points:
        if not any(folder == q[1] for q in todo):
            print(f"skip {folder} (completed)")
    failed = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run_point, args.binary, args.case, folder, ov): folder for _, folder, ov in todo}
        for fut in concurrent.futures.as_completed(futures):
            folder = futures[fut]
            rc = fut.result()
            print(f"{'done' if rc == 0 else f'FAILED (exit {rc})'} {folder}")
            if rc != 0:
                failed.append(folder)

    table, series = [], []
    for params, folder, _ in points:
        if not run_summary.completed(folder):
            continue
        c, derived, ts = damping.load_run(folder)
        rows = damping.cycles(ts, damping.moving_mass(derived, args.mass_ratio),
                              float(c.get("scheme", {}).get("gravity", 9.81)))
        table += [{**params, **r} for r in rows]
        series.append((os.path.basename(folder), rows))
    os.makedirs(args.output, exist_ok=True)
    csv_path = os.path.join(args.output, "sweep.csv")
    damping.write_csv(csv_path, table, first=("release_amplitude", "fill_height", "liquid"))
    damping.plot(series, os.path.join(args.output, "sweep.png"), title="damping over the sweep")
    print(f"{len(table)} cycles of {len(series)} runs -> {csv_path}, {os.path.join(args.output, 'sweep.png')}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
