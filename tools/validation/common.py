"""What the cases of the validation suite share: the paths, the run declarations (R), the case files'
metadata, a run folder's data (RunData), the cost column and small formatting helpers."""
import fcntl
import glob
import math
import os
import re
import tomllib

import matplotlib.pyplot as plt
import h5py
import numpy as np
import run_archive
import run_summary


REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASES_DIR = os.path.join(REPO, "cases", "validation")
# Copies of ../shared/data (the reference data), so that a clone alone can run the suite.
DATA_DIR = os.path.join(CASES_DIR, "reference")
FIG_REL = "figures/validation"


# A run of the suite: id, case file (relative to the repository), overrides, label ("validation" or
# "validation-long").
def R(id, case, sets=(), label="validation"):
    return dict(id=id, case=case, sets=list(sets), label=label)


T_PAPER = 1 / 6.51  # s, the forcing period of the paper's case


# mu^T/mu (the paper's figure 14 is at 5.2 T), oil and water at the same N = 15 (the default
# case's resolution). Before the no-slip wall fix (scheme.no_slip_continuity = false, a60f83d) oil
# did not get past ~3.3 T at N = 15 and the suite used N = 12 (docs/validation_notes.md).
# Snapshots every T/10 land on 2 T, 4 T and 5.2 T.
MU_TIMES = (2.0, 4.0, 5.2)  # t / T


# --------------------------------------------------------------------------------------------
# Case files: validation metadata in comment lines "#validation key = value" (TOML), because the
# solver refuses unknown keys. read_meta(path) gives them as a dict.
# --------------------------------------------------------------------------------------------
def in_use(folder):
    """Who holds the run folder's lock (sloshsph's flock on <folder>/.lock, the line it wrote), or
    None when no process does: a folder in use must not be removed."""
    path = os.path.join(folder, ".lock")
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return None  # closing the descriptor releases it
    except BlockingIOError:
        with open(path) as f:
            return f.read().strip() or "a process"
    finally:
        os.close(fd)


def read_meta(path):
    lines = []
    with open(path) as f:
        for line in f:
            if line.startswith("#validation "):
                lines.append(line[len("#validation "):])
    return tomllib.loads("".join(lines))


def read_case(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


# --------------------------------------------------------------------------------------------
# Reading run folders
# --------------------------------------------------------------------------------------------
class RunData:
    def __init__(self, folder):
        self.folder = folder
        self.case = read_case(os.path.join(folder, "case.toml"))
        self.derived = read_case(os.path.join(folder, "derived.toml"))
        # The series: every step, or the blocks of a digest (run_archive) and the steps after them.
        self.ts, blocks, full = run_archive.read_series(folder)
        self.reduced = run_archive.reductions(full, blocks)
        self.from_blocks = blocks is not None
        self.summary = run_summary.read(folder)
        self.N = int(self.case["resolution"]["N"])
        self.dr = float(self.derived["dr"])
        self.n = int(self.derived["n_fluid"])

    def snapshot_files(self):
        return sorted(glob.glob(os.path.join(self.folder, "snapshots", "snap_*.h5")))

    def snapshots(self):
        for f in self.snapshot_files():
            with h5py.File(f, "r") as h:
                yield float(h.attrs["time"]), h["position"][:]

    def snapshot_near(self, t, fields):
        """The snapshot nearest time t: (its time, {field: array}); None when there is none."""
        files = self.snapshot_files()
        times = []
        for f in files:
            with h5py.File(f, "r") as h:
                times.append(float(h.attrs["time"]))
        if not times:
            return None
        i = int(np.argmin(np.abs(np.array(times) - t)))
        with h5py.File(files[i], "r") as h:
            return times[i], {k: h[k][:] for k in fields}


def extreme(rd, col, kind):
    """The largest |col| (kind "absmax"), largest or smallest value over a run's whole series,
    also for a run known from its digest only in blocks (RunData.reduced). Blocks keep a state
    column's last value only: a reduction the digest does not carry cannot be taken from them."""
    key = f"{col}__{kind}"
    if key in getattr(rd, "reduced", {}):
        return rd.reduced[key]
    if getattr(rd, "from_blocks", False):
        raise ValueError(f"{rd.folder}: its digest keeps no {kind} of {col} (run_archive.EXTREMA)")
    v = np.asarray(rd.ts[col], float)
    return float(dict(absmax=lambda: np.max(np.abs(v)), max=v.max, min=v.min)[kind]())


def integral(rd, col):
    """The trapezoidal integral over t of a power column of a run's series (see extreme)."""
    if f"int_{col}" in getattr(rd, "reduced", {}):
        return rd.reduced[f"int_{col}"]
    if getattr(rd, "from_blocks", False):
        raise ValueError(f"{rd.folder}: its digest keeps no integral of {col} (run_archive.INTEGRALS)")
    v, t = np.asarray(rd.ts[col], float), np.asarray(rd.ts["time"], float)
    return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(t)))


COST_HEADER = "wall time (all sittings) / particle-steps per core-second"


def cost(rd):
    """Wall time and throughput of a run, over all the processes it took (run.log has one
    `$ command` line each; its progress lines give each process's wall time and last step, its
    --threads the cores): total wall, and particle-steps per core-second = n * steps / sum of
    wall * threads. Without run.log, summary.md (one process)."""
    wall = rd.summary.get("wall time", float("nan"))
    rate = rd.summary.get("particle-steps per second", float("nan"))
    steps = rd.summary.get("steps", float("nan"))
    try:
        with open(os.path.join(rd.folder, "run.log")) as f:
            log = f.read()
    except OSError:
        log = ""
    walls, cores = [], []
    for s in sittings(log):
        walls.append(s["wall"])
        cores.append(s["wall"] * s["threads"])
        steps = s["step"]
    if walls:
        wall = sum(walls)
        rate = rd.n * steps / sum(cores) if sum(cores) > 0 else float("nan")
    return dict(wall=wall, rate=rate, steps=steps, sittings=len(walls))


# A progress line of sloshsph (app/main.cpp, run/output.cpp): "t = 0.5 / 4.032 s ( 12.4%)  step ...  wall 3.2 s  ETA 120 s".
PROGRESS = re.compile(r"t = ([0-9.e+-]+) / ([0-9.e+-]+) s\s+(?:\(\s*[0-9.]+%\)\s+)?step (\d+) .*?wall ([0-9.]+) s\s+ETA (\d+) s")


def sittings(log):
    """The processes of a run from its run.log (one `$ command` line each, then progress lines):
    for each that got to a progress line, its threads and the last line's t, t_end (s), percent,
    step, wall time (s, this process) and the ETA (s) it printed."""
    out = []
    for seg in re.split(r"^\$ ", log, flags=re.M)[1:]:
        lines = PROGRESS.findall(seg)
        if not lines:
            continue
        th = re.search(r"--threads (\d+)", seg.split("\n", 1)[0])
        t, t_end, step, wall, eta = (float(x) for x in lines[-1])
        out.append(dict(threads=int(th.group(1)) if th else 1, t=t, t_end=t_end, percent=100 * t / t_end,
                        step=int(step), wall=wall, eta=eta))
    return out


def read_data(name):
    path = os.path.join(DATA_DIR, name)
    with open(path) as f:
        lines = f.read().splitlines()
    header = "\n".join(line for line in lines if line.startswith("#"))
    body = [line for line in lines if line.strip() and not line.startswith("#")]
    names = body[0].split(",")
    values = np.array([[float(v) for v in line.split(",")] for line in body[1:]])
    return {n: values[:, i] for i, n in enumerate(names)}, header


# --------------------------------------------------------------------------------------------
# Post-processing, one function per case: returns dict(tables=[...], checks=[...], figures=[...],
# text=[...]). A table: dict(header=[...], rows=[[...]]); a check: dict(name, measured, reference,
# tolerance, passed).
# --------------------------------------------------------------------------------------------
def percent_share(f):
    """A fraction as a whole percent, but never "0%" or "100%" for a share that is not exactly that
    (99.9% of the particles below 5 with a max of 8 must not read "100%")."""
    p = 100 * f
    if p == 0 or p == 100 or 0.5 <= p < 99.5:
        return f"{p:.0f}%"
    return "< 0.1%" if p < 0.05 else "> 99.9%" if p > 99.95 else f"{p:.1f}%"


def fmt(x, spec=".4g"):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "—"
    return format(x, spec)


def savefig(fig, folder, name, tight=True):
    os.makedirs(folder, exist_ok=True)
    if tight:  # not with a colour bar shared by several axes (tight_layout cannot place it)
        fig.tight_layout()
    path = os.path.join(folder, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
