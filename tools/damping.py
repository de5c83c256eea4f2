#!/usr/bin/python3
"""Damping per oscillation cycle of one or several sloshsph runs (imposed or spring-mounted tank).

    /usr/bin/python3 tools/damping.py RUN [RUN ...] [--mass-ratio R] [-o OUTDIR]

Reads the documented outputs (timeseries.csv, case.toml, derived.toml) and writes, per run,
RUN/damping.csv (or OUTDIR/<run name>_damping.csv) and one plot, damping.png, of the damping
ratios of every run against the peak tank acceleration of the cycle.

A cycle runs from one top of the tank's stroke (a local maximum of z_tank) to the next. Per cycle:

  amplitude     X = (z_top,start + z_top,end) / 4 - z_bottom / 2: the mean half-stroke of the cycle, the
                bottom being the lowest z between the two tops
  peak_acc      max |a_tank| over the cycle (m/s^2), and in units of g
  E_D_liquid    energy dissipated by the liquid in the cycle, E_D(t_end) - E_D(t_start) (J)
  E_D_struct    the same for the structural damping (spring_mass runs; 0 otherwise)
  E_osc         1/2 M omega^2 X^2: the energy of an oscillator of total moving mass M at that
                amplitude, omega = 2 pi / cycle period (J)
  zeta_liquid   E_D_liquid / (4 pi E_osc): the equivalent viscous damping ratio the liquid gives
                the tank-liquid system (energy dissipated per cycle = 4 pi zeta E_osc)
  zeta_decay    delta / sqrt(4 pi^2 + delta^2), delta = ln(X_k / X_k+1): the damping ratio of the
                whole system from the decay of the amplitude (structure included; for an imposed
                law, that of its envelope); empty for the last cycle

M is the moving_mass of derived.toml for a spring_mass run, else --mass-ratio (default 10, the
spring_mass default) times the liquid mass: "the damping ratio this liquid would give a tank of
that mass". Needs Debian's python3-numpy and python3-matplotlib.
"""
import argparse
import csv
import math
import os
import sys
import tomllib

import numpy as np

COLUMNS = ["cycle", "t_start", "t_end", "period", "amplitude", "peak_acc", "peak_acc_g", "E_D_liquid",
           "E_D_struct", "E_osc", "zeta_liquid", "zeta_decay"]


def load_run(folder):
    if not os.path.exists(os.path.join(folder, "timeseries.csv")):
        raise SystemExit(f"{folder}: not a sloshsph run folder (no timeseries.csv)")
    with open(os.path.join(folder, "case.toml"), "rb") as f:
        case = tomllib.load(f)
    with open(os.path.join(folder, "derived.toml"), "rb") as f:
        derived = tomllib.load(f)
    ts = np.genfromtxt(os.path.join(folder, "timeseries.csv"), delimiter=",", names=True, comments="#")
    _, last = np.unique(ts["step"][::-1], return_index=True)  # a restart may repeat steps: keep the last
    return case, derived, ts[::-1][last]


def moving_mass(derived, mass_ratio):
    return float(derived["moving_mass"]) if "moving_mass" in derived else mass_ratio * float(derived["liquid_mass"])


def cycles(ts, M, g=9.81):
    """The rows of the damping table (dicts with COLUMNS) of one time series."""
    t, z, v, a = ts["time"], ts["z_tank"], ts["v_tank"], ts["a_tank"]
    ED = ts["E_D"]
    ED_s = ts["E_D_struct"] if "E_D_struct" in ts.dtype.names else np.zeros_like(t)
    # Tops: v changes from > 0 to <= 0 (the row where it does is the top, to one step).
    tops = [k for k in range(1, len(t)) if v[k - 1] > 0 and v[k] <= 0]
    rows = []
    for c, (i, j) in enumerate(zip(tops[:-1], tops[1:])):
        X = 0.25 * (z[i] + z[j]) - 0.5 * z[i:j + 1].min()  # mean half-stroke: the amplitude mid-cycle
        period = t[j] - t[i]
        omega = 2 * math.pi / period
        E_osc = 0.5 * M * omega ** 2 * X ** 2
        peak = float(np.abs(a[i:j + 1]).max())
        dED = float(ED[j] - ED[i])
        rows.append({"cycle": c + 1, "t_start": t[i], "t_end": t[j], "period": period, "amplitude": X,
                     "peak_acc": peak, "peak_acc_g": peak / g, "E_D_liquid": dED, "E_D_struct": float(ED_s[j] - ED_s[i]),
                     "E_osc": E_osc, "zeta_liquid": dED / (4 * math.pi * E_osc) if E_osc > 0 else float("nan"),
                     "zeta_decay": float("nan")})
    for r, s in zip(rows[:-1], rows[1:]):
        if r["amplitude"] > 0 and s["amplitude"] > 0:
            delta = math.log(r["amplitude"] / s["amplitude"])
            r["zeta_decay"] = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    return rows


def write_csv(path, rows, first=()):
    """Writes the rows (dicts): the columns `first` (the sweep's parameters), then COLUMNS."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(list(first) + COLUMNS)
        for r in rows:
            w.writerow([r[c] for c in list(first) + COLUMNS])


def plot(series, path, title="damping per cycle"):
    """series: list of (label, rows). zeta_liquid (filled) and zeta_decay (open) against peak acceleration / g."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for k, (label, rows) in enumerate(series):
        color = f"C{k % 10}"
        acc = [r["peak_acc_g"] for r in rows]
        ax.plot(acc, [r["zeta_liquid"] for r in rows], "o-", color=color, label=f"{label}: liquid")
        ax.plot(acc, [r["zeta_decay"] for r in rows], "s--", mfc="none", color=color, label=f"{label}: decay")
    ax.set_xlabel("peak tank acceleration of the cycle / g")
    ax.set_ylabel("equivalent damping ratio")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    if series:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="run folders")
    ap.add_argument("--mass-ratio", type=float, default=10.0,
                    help="total moving mass / liquid mass for runs without a spring_mass law (default 10)")
    ap.add_argument("-o", "--output", help="folder for the CSV files and damping.png (default: each run's folder)")
    args = ap.parse_args(argv)
    series = []
    for run in args.runs:
        case, derived, ts = load_run(run)
        rows = cycles(ts, moving_mass(derived, args.mass_ratio), float(case.get("scheme", {}).get("gravity", 9.81)))
        out = args.output or run
        os.makedirs(out, exist_ok=True)
        name = "damping.csv" if not args.output else f"{case['name']}_damping.csv"
        write_csv(os.path.join(out, name), rows)
        series.append((case["name"], rows))
        print(f"{run}: {len(rows)} cycles -> {os.path.join(out, name)}")
    png = os.path.join(args.output or args.runs[0], "damping.png")
    plot(series, png)
    print(f"plot: {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
