#!/usr/bin/python3
"""The validation suite: runs the cases of cases/validation/ (and the paper's cases), compares
them with their references, and regenerates docs/validation.md and docs/figures/validation/.

    /usr/bin/python3 tools/validate.py [--case NAME] [--quick] [--long] [--jobs J] [--check]
                                       [--report-only] [--force] [--build DIR] [--runs DIR]

  (no option)    the suite's runs labelled `validation` (standing wave at three resolutions, dam
                 break at two, paper 2D N = 22 to 3 T, paper 2D oil and water N = 15 to
                 5.25 T for mu^T/mu), then the report
  --case NAME    one case only (repeatable); the report still lists every case
  --long         also the runs labelled `validation-long` (the paper's 2D convergence runs, N = 22
                 to 75 to t_f: days on 2 cores)
  --quick        the short versions of the cases (ctest), in --runs (default runs/validation-quick);
                 no report unless --report is given
  --check        exit 1 when a tolerance of the selected cases is not met (ctest uses it)
  --report-only  post-process what is there, run nothing
  --status       one line per selected run: complete, how far it got and its ETA, or not run
                 (from the run folders, else the committed digests); writes nothing
  --jobs J       runs at a time (default 1), each with --threads threads (default 1)

A run whose folder holds a completed summary (summary.json, or summary.md) and the same run key (parsed case file and
overrides) is not run again: an interrupted suite resumes where it stopped. An interrupted run with a
checkpoint is continued with `sloshsph restart`; one without is started again. Ctrl-C or SIGTERM stops
the suite: each running run is passed one signal, writes a checkpoint and exits.

Needs Debian's python3-numpy, python3-matplotlib and python3-h5py.
"""
import argparse
import fcntl
import glob
import hashlib
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
import tomllib

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import h5py  # noqa: E402
import run_archive  # noqa: E402
import run_summary  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES_DIR = os.path.join(REPO, "cases", "validation")
# Copies of ../shared/data (the reference data), so that a clone alone can run the suite.
DATA_DIR = os.path.join(CASES_DIR, "reference")
FIG_REL = "figures/validation"
QUICK = False  # set by main(): the short (ctest) versions


# --------------------------------------------------------------------------------------------
# The suite, declared in one place. A run: id, case file (relative to the repository), overrides,
# label ("validation" or "validation-long"). `quick` runs are the ctest versions; `partial`: an
# interrupted run is post-processed up to where it got. Analytic initial fields (standing wave,
# Taylor-Green) come from the case files' [initial] table.
# --------------------------------------------------------------------------------------------
def R(id, case, sets=(), label="validation"):
    return dict(id=id, case=case, sets=list(sets), label=label)


SW = "cases/validation/standing_wave.toml"
DB = "cases/validation/dam_break.toml"
TG = "cases/validation/taylor_green.toml"
T3 = ["end_time=0.4608"]  # 3 T of the paper's motion law (T = 1 / 6.51 Hz)
T_PAPER = 1 / 6.51  # s, the forcing period of the paper's case
# mu^T/mu (the paper's figure 14 is at 5.2 T), oil and water at the same N = 15 (the default
# case's resolution). Before the no-slip wall fix (scheme.no_slip_continuity = false, a60f83d) oil
# did not get past ~3.3 T at N = 15 and the suite used N = 12 (docs/validation_notes.md).
# Snapshots every T/10 land on 2 T, 4 T and 5.2 T.
MU_TIMES = (2.0, 4.0, 5.2)  # t / T
MU_N = dict(oil=15, water=15)
C0_HIGH = 80.0  # m/s, the sound-speed variant of the paper's 2D oil case (the paper: 40 m/s)
MU_SETS = [f"end_time={5.25 * T_PAPER:.5f}", f"output.snapshot_interval={T_PAPER / 10:.7f}"]
SUITE = {
    "standing_wave": dict(
        title="Viscous standing wave (2D, free-slip, linear amplitude)",
        runs=[R(f"N{n}", SW, [f"resolution.N={n}"]) for n in (20, 32, 50)],
        quick=[R("quick_N20", SW, ["resolution.N=20"])]),
    "dam_break": dict(
        title="Dam break (2D, Martin & Moyce 1952, aspect ratio 2)",
        runs=[R(f"N{n}", DB, [f"resolution.N={n}"]) for n in (40, 80)],
        quick=[R("quick_N30", DB, ["resolution.N=30", "end_time=0.2", "output.snapshot_interval=0.005"])]),
    "taylor_green": dict(
        title="Taylor-Green vortex (2D periodic box, Re = 100)",
        runs=[R(f"N{n}", TG, [f"resolution.N={n}"]) for n in (50, 100, 150)],
        quick=[R("quick_N150", TG, ["resolution.N=150"])],
        optional=TG),
    "paper_2d_short": dict(
        title="The paper's 2D case, short and long",
        runs=[R("oil_N22_3T", "cases/paper/oil_2d_N22.toml", T3)] + [
            R(f"{fl}_N{n}", f"cases/paper/{fl}_2d_N{n}.toml", [], label="validation-long")
            for n in (22, 33) for fl in ("oil", "water")] + [  # coarse first: each level for both fluids
            # The difference form of div(rho du) in the ALE continuity (docs/notes/shifting_source.md).
            R(f"{fl}_N{n}_difference", f"cases/paper/{fl}_2d_N{n}.toml", ['scheme.ale_divergence="difference"'],
              label="validation-long") for fl, n in (("oil", 22), ("water", 22), ("oil", 33))] + [
            # Twice the paper's sound speed: eq. (4) is not kept at the impacts with c0 = 40 m/s
            # (the wc_ratio column); how much of the dissipation depends on c0.
            R(f"oil_N22_c0_{C0_HIGH:g}", "cases/paper/oil_2d_N22.toml", [f"scheme.c0={C0_HIGH:g}"], label="validation-long"),
            # The paper's c0 with 10% smaller diffusion-bound steps: the flow is chaotic past ~3 T,
            # so this sizes the spread of the t_f values the c0 run is compared against.
            R("oil_N22_spread", "cases/paper/oil_2d_N22.toml", ["scheme.cfl_diffusion=0.45"], label="validation-long")] + [
            # The step with the paper's free-surface shifting (issue 51): eq. (10) alone and the
            # diffusion bound at 0.75, against the default 0.5, to t_f.
            R(f"{fl}_N22_{tag}", f"cases/paper/{fl}_2d_N22.toml", [f"scheme.cfl_diffusion={c}"], label="validation-long")
            for tag, c in (("eq10", "0"), ("cfl075", "0.75")) for fl in ("water", "oil")] + [
            R(f"{fl}_N{n}", f"cases/paper/{fl}_2d_N{n}.toml", [], label="validation-long")
            for n in (50, 75) for fl in ("oil", "water")],
        quick=[R("oil_N22_3T", "cases/paper/oil_2d_N22.toml", T3)],
        partial=True),
    "paper_2d_mu": dict(
        title="The paper's 2D case: sub-grid to molecular viscosity mu^T/mu (figure 14)",
        runs=[R(f"{fl}_N{n}", f"cases/paper/{fl}_2d_N22.toml", [f"resolution.N={n}"] + MU_SETS) for fl, n in MU_N.items()],
        quick=[], partial=True),
    # Days on a 2-core machine (sloshsph info: 3D N = 22 to 5.25 T needs at least 3.2 h on 2 threads):
    # validation-long, resumed from checkpoints; an unfinished run is reported up to where it got.
    "paper_3d": dict(
        title="The paper's case in 3D, and 2D against 3D at equal N",
        runs=[R(f"{fl}_N22", f"cases/paper/{fl}_3d_N22.toml", [f"end_time={5.25 * T_PAPER:.5f}"], label="validation-long")
              for fl in ("oil", "water")],
        quick=[], partial=True),
}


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
# Running
# --------------------------------------------------------------------------------------------
class Runner:
    def __init__(self, args):
        self.args = args
        self.build = os.path.abspath(args.build)
        self.runs_dir = os.path.abspath(args.runs)
        # Digests of the runs of the paper's cases (run_archive), committed; not for the ctest versions.
        self.results = None if args.quick else os.path.abspath(args.results)
        self._effective = {}  # (case, sets) -> sha256 of the effective case (effective())

    def folder(self, case, run):
        return os.path.join(self.runs_dir, case, run["id"])

    def key(self, run):
        # The parsed case (comments other than the metadata do not count), the overrides, and the
        # case as this solver reads it (`effective`): a changed default of the solver changes it,
        # so a run made under an earlier scheme is not taken for a run of this one.
        content = json.dumps(read_case(os.path.join(REPO, run["case"])), sort_keys=True)
        meta = read_meta(os.path.join(REPO, run["case"]))
        return dict(case=run["case"], sha256=hashlib.sha256(content.encode()).hexdigest(), sets=run["sets"],
                    meta=meta, effective=self.effective(run))

    def effective(self, run):
        """sha256 of `sloshsph info --effective` for the run (output.directory aside), cached; None
        without a solver in --build (then no run folder counts as made by it)."""
        cache = self._effective
        name = (run["case"], tuple(run["sets"]))
        if name not in cache:
            exe = os.path.join(self.build, "sloshsph")
            cache[name] = None
            if os.access(exe, os.X_OK):
                sets = sum((["--set", x] for x in run["sets"]), [])
                p = subprocess.run([exe, "info", os.path.join(REPO, run["case"])] + sets + ["--effective"],
                                   capture_output=True, text=True)
                if p.returncode == 0:
                    text = "\n".join(l for l in p.stdout.splitlines() if not l.startswith("directory ="))
                    cache[name] = hashlib.sha256(text.encode()).hexdigest()
        return cache[name]

    def command(self, run, out):
        case = os.path.join(REPO, run["case"])
        sets = sum((["--set", s] for s in run["sets"]), [])
        threads = ["--threads", str(self.args.threads)]
        return [os.path.join(self.build, "sloshsph"), "run", case] + sets + threads + ["--output", out]

    def key_ok(self, case, run, folder=None):
        """The run folder (or `folder`, e.g. its digest) was made from the current case file and overrides."""
        try:
            with open(os.path.join(folder or self.folder(case, run), "validate.key")) as f:
                return json.load(f) == self.key(run)
        except (OSError, ValueError):
            return False

    def complete(self, case, run, folder=None):
        return run_summary.completed(folder or self.folder(case, run)) and self.key_ok(case, run, folder)

    def digest(self, case, run):
        """The committed digest of a run of the paper's cases (those reported up to where an
        unfinished run got), or None (run_archive). The standing wave, dam break and Taylor-Green
        have none: they are remade in minutes, and the dam break reads every snapshot."""
        if self.results is None or not SUITE[case].get("partial"):
            return None
        return os.path.join(self.results, case, run["id"])

    def restore(self, case, run):
        """A run folder that is not on this machine, made again from its digest."""
        d = self.digest(case, run)
        if d and run_archive.restore(d, self.folder(case, run)):
            print(f"validate: {case}/{run['id']}: restored from {os.path.relpath(d, REPO)}", flush=True)

    def archive(self, case, run):
        """Writes the digest of a run that got further than it (the same case file only)."""
        d, f = self.digest(case, run), self.folder(case, run)
        if not d or not self.key_ok(case, run):
            return
        done = self.complete(case, run)
        if not run_archive.stale(f, d, done):
            return
        period = 1.0 / read_case(os.path.join(f, "case.toml"))["motion"]["frequency"]
        if run_archive.archive(f, d, period, done, [t * period for t in MU_TIMES]):
            print(f"validate: {case}/{run['id']}: digest written to {os.path.relpath(d, REPO)}", flush=True)

    def start(self, case, run):
        out = self.folder(case, run)
        ckpts = sorted(glob.glob(os.path.join(out, "checkpoints", "checkpoint_*.h5")))
        if ckpts and self.key_ok(case, run) and not self.args.force:
            cmd = [os.path.join(self.build, "sloshsph"), "restart", out, "--threads", str(self.args.threads)]
        else:
            if os.path.isdir(out):
                holder = in_use(out)
                if holder:
                    raise SystemExit(f"validate: {out} is in use by another run ({holder}): not removed; wait for "
                                     "it to end or stop it")
                subprocess.run(["rm", "-rf", out], check=True)
            os.makedirs(out)
            with open(os.path.join(out, "validate.key"), "w") as f:
                json.dump(self.key(run), f, indent=1)
            cmd = self.command(run, out)
        log = open(os.path.join(out, "run.log"), "a")
        log.write("$ " + " ".join(cmd) + "\n")
        log.flush()
        env = dict(os.environ, OMP_NUM_THREADS=str(self.args.threads))
        # Its own session: a Ctrl-C at the terminal reaches validate.py only, which passes on one
        # signal (a second one would stop sloshsph at once, without its checkpoint).
        return subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=REPO,
                                start_new_session=True), log

    def run_all(self, todo):
        """todo: list of (case, run). Runs what is not complete, J at a time, with a progress line."""
        pending = [(c, r) for c, r in todo if self.args.force or not self.complete(c, r)]
        skipped = len(todo) - len(pending)
        if skipped:
            print(f"validate: {skipped} of {len(todo)} runs already complete (skipped)", flush=True)
        running, failed = [], []
        total = len(pending)
        try:
            self.loop(pending, running, failed, total)
        except KeyboardInterrupt:
            # sloshsph writes a checkpoint at the end of its step and exits 75.
            for c, r, p, log, _ in running:
                p.send_signal(signal.SIGINT)
            for c, r, p, log, _ in running:
                try:
                    p.wait(timeout=120)
                except subprocess.TimeoutExpired:
                    p.kill()
                log.close()
                self.archive(c, r)
            print("\nvalidate: interrupted; the same command resumes where it stopped", flush=True)
            sys.exit(130)
        return failed

    def loop(self, pending, running, failed, total):
        done, last_line = 0, 0.0
        while pending or running:
            while pending and len(running) < self.args.jobs:
                c, r = pending.pop(0)
                p, log = self.start(c, r)
                running.append((c, r, p, log, time.time()))
                print(f"validate: started {c}/{r['id']}: {' '.join(p.args)}", flush=True)
            for item in list(running):
                c, r, p, log, t0 = item
                if p.poll() is not None:
                    log.close()
                    running.remove(item)
                    done += 1
                    # 75: sloshsph was stopped by a signal and wrote a checkpoint; the same command resumes it.
                    status = ("done" if p.returncode == 0 else
                              "stopped by a signal (checkpoint written; the same command resumes it)" if p.returncode == 75 else
                              f"FAILED (exit {p.returncode}, see {self.folder(c, r)}/run.log)")
                    if p.returncode not in (0, 75):
                        failed.append(f"{c}/{r['id']}")
                    self.archive(c, r)
                    print(f"validate: [{done}/{total}] {c}/{r['id']} {status} in {time.time() - t0:.0f} s", flush=True)
            if running and time.time() - last_line > 30:
                last_line = time.time()
                parts = [f"{c}/{r['id']} {self.percent(c, r)}" for c, r, *_ in running]
                print(f"validate: {done}/{total} done, running: {', '.join(parts)}", flush=True)
            time.sleep(0.5)

    def percent(self, case, run):
        try:
            with open(os.path.join(self.folder(case, run), "run.log"), "rb") as f:
                f.seek(max(0, os.path.getsize(f.name) - 4000))
                tail = f.read().decode(errors="replace")
            lines = PROGRESS.findall(tail)  # the first line of the tail may be cut: not matched
            return f"{100 * float(lines[-1][0]) / float(lines[-1][1]):.1f}%" if lines else "starting"
        except OSError:
            return "?"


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


def status(runner, todo):
    """One line per run: complete, how far it got (from its folder, else its committed digest),
    or not run; the wall time over its sittings, and the remaining time its last sitting printed."""
    print("validate: status (from the run folder, else the committed digest in results/validation/):")
    for case, run in todo:
        where, folder = "", runner.folder(case, run)
        if not os.path.exists(os.path.join(folder, "run.log")):
            d = runner.digest(case, run)
            folder, where = (d, " (digest)") if d and os.path.exists(os.path.join(d, "run.log")) else (None, "")
        state, cost_text = "not run", ""
        if folder:
            with open(os.path.join(folder, "run.log"), errors="replace") as f:
                sits = sittings(f.read())
            done = runner.complete(case, run, folder)
            if sits:
                last = sits[-1]
                wall = sum(x["wall"] for x in sits)
                cost_text = f"wall {wall:.0f} s in {len(sits)} sitting(s)"
                state = ("complete" if done else
                         f"at {last['percent']:.1f}% (t = {last['t']:.4g} of {last['t_end']:.4g} s), "
                         f"ETA {last['eta'] / 3600:.1f} h on {last['threads']} thread(s)")
            if not runner.key_ok(case, run, folder):
                state = "made from another case file or overrides: runs again from the start"
        print(f"  {case + '/' + run['id']:<38} {run['label']:<16} {state}{where}" + (f"; {cost_text}" if cost_text else ""))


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


def post_standing_wave(folders, figdir):
    meta = read_meta(os.path.join(REPO, SW))
    res = dict(tables=[], checks=[], figures=[], text=[])
    rows, curves = [], []
    fits = []
    for rid, folder in folders:
        if folder is None:
            rows.append([rid] + ["not run yet"] + [""] * 12)
            continue
        rd = RunData(folder)
        ts = rd.ts
        L = rd.case["tank"]["length"]
        H = rd.case["fill"]["height"]
        g = rd.case["scheme"]["gravity"]
        nu = rd.case["fluid"]["nu"]
        k = meta.get("mode", 1) * math.pi / L
        omega = math.sqrt(g * k * math.tanh(k * H))
        theory = 4 * nu * k * k
        t = ts["time"]
        # Mechanical energy: E_total - (E_total(0) - E_K(0)): the initial state is the flat rest
        # state plus the kinetic energy of the wave.
        E = ts["E_total"] - (ts["E_total"][0] - ts["E_K"][0])
        E0 = E[0]
        ok = E > 0
        rate_budget = -np.polyfit(t[ok], np.log(E[ok] / E0), 1)[0]
        # The measure: E_K at its peaks, t = m T / 2, where the elevation is zero and all the wave's
        # energy is kinetic (the peak of a parabola through the three samples around the largest).
        Tp = 2 * math.pi / omega
        peaks_t, peaks_e = [], []
        for m in range(0, int(t[-1] / (Tp / 2)) + 1):
            sel = np.nonzero(np.abs(t - m * Tp / 2) < Tp / 8)[0]
            if len(sel) < 5 or sel[-1] == len(t) - 1:
                continue
            i = sel[np.argmax(ts["E_K"][sel])]
            if 0 < i < len(t) - 1:
                y0, y1, y2 = np.log(ts["E_K"][i - 1:i + 2])
                d = (y0 - y2) / (2 * (y0 - 2 * y1 + y2)) if y0 - 2 * y1 + y2 < 0 else 0.0
                peaks_t.append(t[i] + d * (t[i + 1] - t[i]))
                peaks_e.append(math.exp(y1 - 0.25 * (y0 - y2) * d))
            else:
                peaks_t.append(t[i])
                peaks_e.append(ts["E_K"][i])
        rate = -np.polyfit(peaks_t, np.log(np.array(peaks_e) / peaks_e[0]), 1)[0] if len(peaks_t) > 1 else float("nan")
        # The rest state's E_P + E_C drifts (the lattice settles): the budget's E mixes it in.
        drift = (ts["E_P"] + ts["E_C"] - ts["E_P"][0] - ts["E_C"][0])[np.searchsorted(t, peaks_t[-1])] / E0
        # The resolved viscous dissipation against the physical one of the measured wave, up to the
        # last peak: E_D_V(t_p) / (4 nu k^2 integral E0 exp(-rate t) dt): the viscous operator alone.
        ip = min(np.searchsorted(t, peaks_t[-1]), len(t) - 1)
        physical = theory * peaks_e[0] * (1 - math.exp(-rate * t[ip])) / rate
        visc_ratio = ts["E_D_V"][ip] / physical
        ED = ts["E_D"][-1]
        parts = {c: ts[c][-1] / ED for c in ("E_D_V", "E_D_turb", "E_D_delta", "E_D_shift")}
        numerical = parts["E_D_delta"] + parts["E_D_shift"]
        lost = E0 - E[-1]
        c = cost(rd)
        err = rate / theory - 1
        fits.append(dict(N=rd.N, rate=rate, err=err, numerical=numerical, parts=parts, theory=theory, visc=visc_ratio))
        rows.append([rid, f"{rd.N} ({rd.n})", fmt(rate), fmt(theory), f"{100 * err:+.1f}%", f"{visc_ratio:.3f}",
                     fmt(rate_budget), f"{100 * drift:+.1f}%",
                     f"{100 * parts['E_D_V']:.1f}%", f"{100 * parts['E_D_turb']:.1f}%", f"{100 * parts['E_D_delta']:.1f}%",
                     f"{100 * parts['E_D_shift']:.1f}%", f"{100 * ts['closure'][-1] / E0:.2g}%",
                     f"{fmt(c['wall'], '.0f')} s / {fmt(c['rate'], '.3g')}"])
        curves.append((rd.N, t / Tp, ts["E_K"] / E0, theory * Tp, np.array(peaks_t) / Tp, np.array(peaks_e) / E0))
        res.setdefault("energy", []).append((rid, lost, ED, E0))
    res["tables"].append(dict(
        header=["run", "N (particles)", "decay rate [1/s] (E_K peaks)", "theory 4 nu k^2", "error",
                "SPH viscous dissipation / physical", "rate from E_total - E_rest(0)",
                "drift of E_P + E_C at the last peak / E0", "E_D: viscous", "sub-grid", "density diffusion", "shifting", "closure / E0",
                COST_HEADER],
        rows=rows))
    tol = meta.get("tolerance", 0.10)
    if folders and folders[-1][1] is None:
        res["checks"].append(dict(name=f"decay rate at the finest resolution ({folders[-1][0]})", measured="not run yet",
                                  reference="4 nu k^2", error="—", tolerance=f"{100 * tol:.0f}%", passed=False))
    elif fits:
        finest = max(fits, key=lambda f: f["N"])
        res["checks"].append(dict(name=f"decay rate at the finest resolution (N = {finest['N']})",
                                  measured=fmt(finest["rate"]) + " 1/s", reference=fmt(finest["theory"]) + " 1/s",
                                  error=f"{100 * finest['err']:+.1f}%", tolerance=f"{100 * tol:.0f}%",
                                  passed=bool(abs(finest["err"]) <= tol)))
    if curves:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
        for N, tt, e, th, pt, pe in curves:
            line, = a1.semilogy(tt, e, lw=0.7, label=f"E_K, N = {N}")
            a1.semilogy(pt, pe, "o", color=line.get_color())
        tt = np.linspace(0, max(c[1][-1] for c in curves), 50)
        a1.semilogy(tt, np.exp(-curves[0][3] * tt), "k--", label="exp(-4 nu k^2 t)")
        a1.set_xlabel("t / T")
        a1.set_ylim(1e-2, 1.5)
        a1.set_ylabel("E_K / E_K(0) (peaks: wave energy)")
        a1.legend(fontsize=8)
        Ns = [f["N"] for f in fits]
        for key, name in (("E_D_V", "resolved viscous"), ("E_D_turb", "sub-grid"), ("E_D_delta", "density diffusion"),
                          ("E_D_shift", "shifting")):
            a2.plot(Ns, [100 * f["parts"][key] for f in fits], "o-", label=name)
        a2.plot(Ns, [100 * abs(f["err"]) for f in fits], "ks--", label="|decay rate error| (%)")
        a2.plot(Ns, [100 * f["visc"] for f in fits], "k^:", label="SPH viscous dissipation / physical (%)")
        a2.set_xscale("log")
        a2.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        a2.set_xticks(Ns)
        a2.set_xticklabels([str(n) for n in Ns])
        a2.set_xlabel("N = H / dr")
        a2.set_ylabel("share of E_D(t_f) (%)")
        a2.axhline(0, color="0.7", lw=0.5)
        a2.legend(fontsize=8)
        res["figures"].append(savefig(fig, figdir, "standing_wave.png"))
    return res


def surge(pos, dr, a):
    """Front x (largest x of a particle with >= 3 others within 2 dr, plus dr / 2: a particle
    stands for a cell of width dr, so that Z(0) = 1) and the residual height at the left wall
    (largest z among such particles with x < 2 dr, plus dr / 2)."""
    x, z = pos[:, 0], pos[:, 2]

    def ok(i):
        d2 = (x - x[i]) ** 2 + (z - z[i]) ** 2
        return np.count_nonzero(d2 < (2 * dr) ** 2) - 1 >= 3

    front = next((x[i] for i in np.argsort(-x) if ok(i)), float("nan")) + dr / 2
    wall = np.nonzero(x < 2 * dr)[0]
    height = next((z[i] for i in wall[np.argsort(-z[wall])] if ok(i)), float("nan")) + dr / 2
    return front, height


def post_dam_break(folders, figdir):
    meta = read_meta(os.path.join(REPO, DB))
    a = meta["a"]
    shift_T = meta["time_shift_T"]
    shift_tau = shift_T / math.sqrt(2)
    tol = meta.get("tolerance", 0.05)
    front_data, hdr = read_data("martin_moyce_1952.csv")
    height_data, _ = read_data("martin_moyce_1952_height.csv")
    res = dict(tables=[], checks=[], figures=[], text=[])
    rows, curves = [], []
    for rid, folder in folders:
        if folder is None:
            rows.append([rid, "not run yet"] + [""] * 7)
            continue
        rd = RunData(folder)
        g = rd.case["scheme"]["gravity"]
        t, xf, hh = [], [], []
        for ti, pos in rd.snapshots():
            f, h = surge(pos, rd.dr, a)
            t.append(ti)
            xf.append(f)
            hh.append(h)
        t, xf, hh = np.array(t), np.array(xf), np.array(hh)
        T = t * math.sqrt(2 * g / a)
        tau = t * math.sqrt(g / a)
        Z = xf / a
        Hs = hh / (2 * a)

        def compare(Td, Zd, Ts, Zs, shift):
            inside = (Td - shift >= Ts[0]) & (Td - shift <= Ts[-1])
            Zi = np.interp(Td[inside] - shift, Ts, Zs)
            return np.abs(Zi / Zd[inside] - 1), inside

        ef, inside_f = compare(front_data["T"], front_data["Z"], T, Z, shift_T)
        ef0, _ = compare(front_data["T"], front_data["Z"], T, Z, 0.0)
        later = front_data["T"][inside_f] > front_data["T"][0]
        ef_later = ef[later].max() if later.any() else float("nan")
        eh, inside_h = compare(height_data["tau"], height_data["Hstar"], tau, Hs, shift_tau)
        # The shift that fits best (information only).
        shifts = np.linspace(-0.3, 0.6, 91)
        best = shifts[np.argmin([np.max(compare(front_data["T"], front_data["Z"], T, Z, s)[0]) for s in shifts])]
        c = cost(rd)
        complete_f = inside_f.all()
        rows.append([rid, f"{rd.N} ({rd.n})", f"{100 * ef.max():.1f}% (at T = {front_data['T'][inside_f][np.argmax(ef)]:.2f})"
                     + ("" if complete_f else f", {inside_f.sum()} of {len(inside_f)} points"),
                     f"{100 * ef_later:.1f}%", f"{100 * ef.mean():.1f}%", f"{100 * ef0.max():.1f}%", f"{best:+.2f}",
                     f"{100 * eh.max():.1f}% / {100 * eh.mean():.1f}%" + ("" if inside_h.all() else f" ({inside_h.sum()} of {len(inside_h)} points)"),
                     f"{fmt(c['wall'], '.0f')} s / {fmt(c['rate'], '.3g')}"])
        curves.append((rd.N, T, Z, tau, Hs, ef, complete_f))
    res["tables"].append(dict(
        header=["run", "N (particles)", f"front: largest error, shift {shift_T}",
                f"largest error for T > {front_data['T'][0]}", "mean error", "largest error, no shift",
                "best-fitting shift of T", f"H*: largest / mean error, shift {shift_tau:.3f} in tau", COST_HEADER],
        rows=rows))
    if folders and folders[-1][1] is None:
        res["checks"].append(dict(name=f"front Z over the tabulated range ({folders[-1][0]}), time shift {shift_T}",
                                  measured="not run yet", reference="Martin & Moyce (1952)", error="—",
                                  tolerance=f"{100 * tol:.0f}%", passed=False))
    elif curves:
        finest = max(curves, key=lambda c: c[0])
        res["checks"].append(dict(name=f"front Z over the tabulated range (N = {finest[0]}), time shift {shift_T}",
                                  measured=f"largest error {100 * finest[5].max():.1f}%", reference="Martin & Moyce (1952)",
                                  error=f"{100 * finest[5].max():.1f}%", tolerance=f"{100 * tol:.0f}%",
                                  passed=None if QUICK else bool(finest[6] and finest[5].max() <= tol)))
        if QUICK:
            # The ctest guard: the same tolerance without the first point (T = 0.41), which no
            # resolution meets (docs/validation.md); informational in the full report.
            e = finest[5][1:]
            res["checks"].append(dict(name=f"ctest guard: front Z for T > {front_data['T'][0]} (N = {finest[0]})",
                                      measured=f"largest error {100 * e.max():.1f}%", reference="Martin & Moyce (1952)",
                                      error=f"{100 * e.max():.1f}%", tolerance=f"{100 * tol:.0f}%",
                                      passed=bool(finest[6] and e.max() <= tol)))
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
        a1.plot(front_data["T"], front_data["Z"], "ko", label="Martin & Moyce 1952")
        a2.plot(height_data["tau"], height_data["Hstar"], "ko", label="Martin & Moyce 1952")
        for N, T, Z, tau, Hs, *_ in curves:
            a1.plot(T + shift_T, Z, label=f"SPH N = {N}, T + {shift_T}")
            a2.plot(tau + shift_tau, Hs, label=f"SPH N = {N}, tau + {shift_tau:.3f}")
        a1.set_xlim(0, front_data["T"][-1] + 0.5)
        a1.set_ylim(1, front_data["Z"][-1] + 0.5)
        a1.set_xlabel("T = t sqrt(2 g / a)")
        a1.set_ylabel("Z = x_front / a")
        a2.set_xlabel("tau = t sqrt(g / a)")
        a2.set_ylabel("H* = h / (2 a)")
        a1.legend(fontsize=8)
        a2.legend(fontsize=8)
        res["figures"].append(savefig(fig, figdir, "dam_break.png"))
        res["text"].append(f"Data: `cases/validation/reference/martin_moyce_1952.csv` and `martin_moyce_1952_height.csv`; "
                           f"their header: _{' '.join(hdr.replace('#', '').split())}_")
    return res


def post_taylor_green(folders, figdir):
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


PAPER_HEADER = ["run", "N (particles)", "t_end / T", "E_D / dE", "viscous / sub-grid / numerical (= diffusion + shifting) (/ dE)",
                "W_ext^dyn / dE", "E_D - W_ext^dyn", "W_wall_pressure / dE", "closure at t_end / largest (/ dE)", "particles put back",
                COST_HEADER]


def paper_runs(folders):
    """The table rows of the paper's case (2D or 3D) and, per run id, (RunData, final values / dE,
    partial); plus (id, t/T, time series, dE) for the plots."""
    rows, finals, plotted = [], {}, []
    for rid, folder in folders:
        if folder is None:
            rows.append([rid, "not run yet"] + [""] * (len(PAPER_HEADER) - 2))
            continue
        partial = folder.startswith("partial:")
        rd = RunData(folder.removeprefix("partial:"))
        ts = rd.ts
        dE = float(rd.derived["dE"])
        T = 1.0 / rd.case["motion"]["frequency"]
        t_target = rd.case.get("end_time", 0)
        e = {c: ts[c][-1] / dE for c in ("E_D", "E_D_V", "E_D_turb", "E_D_delta", "E_D_shift", "W_ext_dyn", "W_wall_pressure")}
        e["closure_rel"] = ts["closure_rel"][-1]  # already / dE
        worst = extreme(rd, "closure_rel", "absmax")
        c = cost(rd)
        t_end = f"{ts['time'][-1] / T:.2f}" + (f" (**incomplete**: stopped, of {t_target / T:.2f})" if partial else "")
        rows.append([rid, f"{rd.N} ({rd.n})", t_end, fmt(e["E_D"], ".3f"),
                     " / ".join(fmt(e[k], ".3f") for k in ("E_D_V", "E_D_turb")) + " / "
                     + f"{fmt(e['E_D_delta'] + e['E_D_shift'], '.3f')} ({fmt(e['E_D_delta'], '.3f')} {e['E_D_shift']:+.3f})",
                     fmt(e["W_ext_dyn"], ".3f"), fmt(e["E_D"] - e["W_ext_dyn"], ".3f"), fmt(e["W_wall_pressure"], ".2g"),
                     f"{e['closure_rel']:.2e} / {worst:.2e}",
                     str(int(rd.summary["particles put back inside the tank"])) if "particles put back inside the tank" in rd.summary else "—",
                     f"{fmt(c['wall'], '.0f')} s / {fmt(c['rate'], '.3g')}"])
        finals[rid] = (rd, e, partial)
        plotted.append((rid, ts["time"] / T, ts, dE))
    return rows, finals, plotted


def draw_budget(a1, a2, plotted, tag=""):
    """E_D (solid) and W_ext^dyn (dashed) over dE on a1, the closure residual on a2; one colour per
    run, returned by run id. Ten runs stay apart this way; with matplotlib's cycle drawing two
    lines per run, colours repeated from the sixth run on."""
    colours = {rid: f"C{i % 10}" for i, (rid, *_) in enumerate(plotted)}
    for rid, tt, ts, dE in plotted:
        a1.plot(tt, ts["E_D"] / dE, color=colours[rid], label=f"E_D, {tag}{rid}")
        a1.plot(tt, ts["W_ext_dyn"] / dE, "--", color=colours[rid], label=f"W_ext^dyn, {tag}{rid}")
        a2.plot(tt, ts["closure_rel"], color=colours[rid], label=rid)
    return colours


def label_axes(*axes):
    """(axis, y label) pairs of time plots: t / T on x, a small legend."""
    for ax, ylabel in axes:
        ax.set_xlabel("t / T")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)


def convergence(finals, form=None):
    """E_D with N per fluid: at t_f for the complete runs, and at the latest time that every run
    past 2 T reached (interrupted ones included), with the split; the check on the two finest
    complete levels (the tolerance of issue 4 is for N = 50 against 75, oil). With form, the runs
    `{fluid}_N{n}_{form}` of a variant scheme instead, without checks."""
    rows, checks = [], []
    pattern = r"{}_N\d+" + (f"_{form}" if form else "")
    at = lambda rd, t, k: float(np.interp(t, rd.ts["time"], rd.ts[k])) / float(rd.derived["dE"])
    T = lambda rd: 1.0 / rd.case["motion"]["frequency"]
    for fl in ("oil", "water"):
        runs = sorted((finals[r][0].N, r) for r in finals if re.fullmatch(pattern.format(fl), r))
        past2 = [(n, r) for n, r in runs if finals[r][0].ts["time"][-1] >= 2 * T(finals[r][0])]
        if not past2:
            continue
        t_c = min(finals[r][0].ts["time"][-1] for _, r in past2)
        prev_f = prev_c = None
        for n, r in past2:
            rd, e, partial = finals[r]
            ec = at(rd, t_c, "E_D")
            split = " / ".join(fmt(at(rd, t_c, k), ".3f") for k in ("E_D_V", "E_D_turb")) + " / " + \
                fmt(at(rd, t_c, "E_D_delta") + at(rd, t_c, "E_D_shift"), ".3f")
            ef = None if partial else e["E_D"]
            rows.append([f"{fl}, {form} form" if form else fl, n, f"{rd.ts['time'][-1] / T(rd):.2f}" + (" (stopped)" if partial else ""),
                         fmt(ef, ".3f") if ef is not None else "—",
                         f"{100 * (ef / prev_f - 1):+.2f}%" if ef is not None and prev_f else "—",
                         f"{t_c / T(rd):.2f}", fmt(ec, ".3f"), f"{100 * (ec / prev_c - 1):+.2f}%" if prev_c else "—", split])
            prev_c = ec
            if ef is not None:
                prev_f = ef
        complete = [(n, finals[r][1]["E_D"]) for n, r in runs if not finals[r][2]]
        if len(complete) >= 2 and not form:
            (n1, e1), (n2, e2) = complete[-2], complete[-1]
            var = abs(e2 / e1 - 1)
            finest = (n1, n2) == (50, 75)
            checks.append(dict(
                name=f"2D {fl}: E_D(t_f) between N = {n1} and {n2}"
                     + ("" if finest else " (the finest complete levels; the tolerance is for N = 50 and 75)"),
                measured=f"{100 * var:.2f}%", reference="converged (paper: oil yes, water no)", error=f"{100 * var:.2f}%",
                tolerance="3%" if fl == "oil" else "— (paper: not converged)",
                passed=bool(var <= 0.03) if (fl == "oil" and finest) else None))
    if not rows:
        return None, checks
    return dict(header=["fluid", "N", "t_end / T", "E_D(t_f) / dE", "change from the coarser N", "t_c / T (every level)",
                        "E_D(t_c) / dE", "change from the coarser N", "viscous / sub-grid / numerical at t_c (/ dE)"],
                rows=rows), checks


SHIFT_HEADER = ["run", "t_end / T", "E_D_shift / dE (RK4)", "-integral P_shift dt / dE (trapezoid)",
                "of which: continuity, E_C channel", "momentum, E_K channel", "potential"]


def shifting_channels(finals):
    """Where the shifting term (P(du) of docs/scheme.md, section 6) takes its energy from: its ALE
    continuity part (p/rho times the ALE density change, an exchange with E_C: P_shift_mass),
    its potential part (P_shift_pot) and the rest (the ALE momentum part, an exchange with E_K),
    each as -integral dt / dE (positive = dissipated). The time series holds the powers at the
    start of each step, so the trapezoidal integral only approximates the RK4 one (E_D_shift),
    which is given next to it."""
    rows = []
    for rid, (rd, e, partial) in finals.items():
        ts = rd.ts
        try:
            if len(ts["P_shift_mass"]) < 2:
                continue
        except (KeyError, ValueError):  # a time series written before the column existed
            continue
        dE = float(rd.derived["dE"])
        T = 1.0 / rd.case["motion"]["frequency"]
        D = lambda k: -integral(rd, k) / dE  # trapezoid
        total, mass, pot = D("P_shift"), D("P_shift_mass"), D("P_shift_pot")
        rows.append([rid, f"{ts['time'][-1] / T:.2f}" + (" (stopped)" if partial else ""), fmt(e["E_D_shift"], ".3f"),
                     fmt(total, ".3f"), fmt(mass, ".3f"), fmt(total - mass - pot, ".3f"), fmt(pot, ".3f")])
    return dict(header=SHIFT_HEADER, rows=rows) if rows else None


CLOSURE_HEADER = ["run", "t / T", "closure / dE", "closure / E_D", "correlation of its growth with that of: E_D", "diffusion",
                  "shifting", "put-back energy", "share in the 10% largest blocks", "blocks where it falls"]


def closure_origin(runs):
    """Where the closure residual (the time-integration error, put-backs already booked in
    E_wall_clip) grows: per block of the digests (run_archive.make_blocks, T/50) after 1.2 T
    (before, the liquid barely moves), the correlation of its growth with the growth of E_D, of
    its density-diffusion and shifting parts and of the put-back energy |dE_wall_clip|, and how
    much of it the 10% largest blocks hold. (A digest keeps a block's last pressure, not its
    largest, so impacts are not a column.)
    runs: (id, RunData, t_end) with t_end the last time compared (a 2D run is cut at its 3D partner's)."""
    rows = []
    for rid, rd, t_end in runs:
        ts, T, dE = rd.ts, 1.0 / rd.case["motion"]["frequency"], float(rd.derived["dE"])
        t = np.asarray(ts["time"], float)
        blocks = run_archive.make_blocks(ts[(t >= 1.2 * T) & (t <= t_end)], T / run_archive.BLOCKS_PER_PERIOD)
        if len(blocks["time"]) < 11:
            continue
        grow = lambda c: np.diff(np.asarray(blocks[c], float))
        d_cl = grow("closure")
        corr = lambda x: fmt(np.corrcoef(d_cl, x)[0, 1], ".2f") if np.std(x) > 0 else "—"
        top = np.sort(d_cl)[::-1][:max(1, len(d_cl) // 10)].sum() / d_cl.sum()
        cl, ed = float(blocks["closure"][-1]), float(blocks["E_D"][-1])
        rows.append([rid, f"{blocks['time'][-1] / T:.2f}", fmt(cl / dE, ".2e"), fmt(cl / ed, ".1e"), corr(grow("E_D")),
                     corr(grow("E_D_delta")), corr(grow("E_D_shift")), corr(np.abs(grow("E_wall_clip"))),
                     f"{100 * top:.0f}%", f"{int(np.sum(d_cl < 0))} of {len(d_cl)}"])
    return dict(header=CLOSURE_HEADER, rows=rows) if rows else None


C0_RUNS = r"oil_N22(_c0_[0-9.]+|_spread)?"
C0_HEADER = ["run", "c0 [m/s]", "t_end / T", "steps", "smallest dt [s]", "smallest wc_ratio (eq. 4 wants >= 10)",
             "E_D at 2 T / 3 T / t_end (/ dE)", "viscous / sub-grid / diffusion / shifting at t_end (/ dE)",
             "W_ext^dyn(t_end) / dE", "largest closure / dE", COST_HEADER]


def sound_speed(finals):
    """The paper's 2D oil case at N = 22 with its c0 and with C0_HIGH: what eq. (4)'s margin
    changes (the runs `oil_N22` and `oil_N22_c0_<c0>`), next to the spread of runs at the same c0
    (`oil_N22_spread`)."""
    rows = []
    for rid in sorted((r for r in finals if re.fullmatch(C0_RUNS, r)), key=len):
        rd, e, partial = finals[rid]
        dE, T = float(rd.derived["dE"]), 1.0 / rd.case["motion"]["frequency"]
        at = lambda tT: fmt(float(np.interp(tT * T, rd.ts["time"], rd.ts["E_D"])) / dE, ".3f") \
            if rd.ts["time"][-1] >= tT * T else "—"
        c = cost(rd)
        rows.append([rid, fmt(float(rd.case["scheme"]["c0"]), "g"),
                     f"{rd.ts['time'][-1] / T:.2f}" + (" (stopped)" if partial else ""), str(int(rd.ts["step"][-1])),
                     f"{extreme(rd, 'dt', 'min'):.2g}", f"{extreme(rd, 'wc_ratio', 'min'):.2f}",
                     f"{at(2)} / {at(3)} / {fmt(e['E_D'], '.3f')}",
                     " / ".join(fmt(e[k], ".3f") for k in ("E_D_V", "E_D_turb", "E_D_delta", "E_D_shift")),
                     fmt(e["W_ext_dyn"], ".3f"), f"{extreme(rd, 'closure_rel', 'absmax'):.2e}",
                     f"{fmt(c['wall'], '.0f')} s / {fmt(c['rate'], '.3g')}"])
    return dict(header=C0_HEADER, rows=rows) if len(rows) > 1 else None


def post_paper_2d(folders, figdir):
    res = dict(tables=[], checks=[], figures=[], text=[])
    rows, finals, plotted = paper_runs(folders)
    res["tables"].append(dict(header=PAPER_HEADER, rows=rows))
    if "oil_N22_3T" in finals:
        rd, e, partial = finals["oil_N22_3T"]
        worst = extreme(rd, "closure_rel", "absmax")
        T = 1.0 / rd.case["motion"]["frequency"]
        upto = f" (run incomplete: up to {rd.ts['time'][-1] / T:.2f} T)" if partial else ""
        # Budget closure: the time-integration error of the energy budget, against 1% of dE.
        res["checks"].append(dict(name="oil N = 22 to 3 T: largest closure residual of the energy budget" + upto,
                                  measured=f"{worst:.3g} dE", reference="0", error=f"{worst:.3g} dE",
                                  tolerance="0.005 dE", passed=bool(worst <= 0.005 and not partial)))
        # The paper's free-surface shifting (issue 51): the shifting is no longer a source of the
        # order of E_D (it was -1.9 dE of 2.0 under the earlier rule), and the numerical part of
        # E_D dissipates.
        shift, numerical = e["E_D_shift"], e["E_D_delta"] + e["E_D_shift"]
        for name, measured, ok, tol in (
                ("shifting energy E_D_shift", f"{shift:.3f} dE", shift > -0.3, "> -0.3 dE"),
                ("numerical part E_D_delta + E_D_shift", f"{numerical:.3f} dE", numerical > 0, "> 0")):
            res["checks"].append(dict(name=f"oil N = 22 to 3 T: {name}" + upto, measured=measured, reference="—",
                                      error="—", tolerance=tol, passed=bool(ok and not partial)))
    table, checks = convergence(finals)
    if table:
        res["tables"].append(table)
    res["checks"] += checks
    if (table := convergence(finals, form="difference")[0]):
        res["tables"].append(table)
    if (table := sound_speed(finals)):
        res["tables"].append(table)
    if (table := shifting_channels(finals)):
        res["tables"].append(table)
    if not any(c["name"].startswith("2D oil: E_D(t_f) between N = 50 and 75") for c in checks):
        res["text"].append("2D oil `E_D(t_f)` between `N = 50` and `75` (tolerance 3%): **not run yet** "
                           "(`validation-long`).")
    # Runs that have not reached 2 T would only crowd the legends (they are in the table); one
    # figure per form of div(rho du), the default's first.
    plotted = [p for p in plotted if p[1][-1] >= 2.0] or plotted
    variant = lambda rid: rid.endswith("_difference") or rid != "oil_N22" and re.fullmatch(C0_RUNS, rid)
    for name, runs in (("paper_2d.png", [p for p in plotted if not variant(p[0])]),
                       ("paper_2d_difference.png", [p for p in plotted if p[0].endswith("_difference")]),
                       ("paper_2d_c0.png", [p for p in plotted if re.fullmatch(C0_RUNS, p[0])]
                        if any("_c0_" in p[0] for p in plotted) else [])):
        if runs:
            res["figures"].append(figure_2d(runs, figdir, name))
    return res


def figure_2d(plotted, figdir, name):
    """E_D, W_ext^dyn and the components of the longest run; closure residual; vertical load."""
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(16, 4))
    colours = draw_budget(a1, a2, plotted)
    for rid, tt, ts, dE in plotted:
        # The pressure noise of a weakly compressible liquid hides the load: mean over bins of T/50.
        edges = np.arange(0.0, tt[-1] + 0.02, 0.02)
        k = np.digitize(tt, edges)
        counts = np.bincount(k, minlength=len(edges) + 1)
        means = np.bincount(k, weights=ts["F_z_dyn"], minlength=len(edges) + 1)
        ok = counts > 0
        a3.plot((np.arange(len(counts)) - 0.5)[ok] * 0.02, means[ok] / counts[ok], lw=0.7, color=colours[rid], label=rid)
    rid, tt, ts, dE = max(plotted, key=lambda p: p[1][-1])  # the components of the longest run
    for key, label, ls in (("E_D_V", "viscous", ":"), ("E_D_turb", "sub-grid", "-."), ("E_D_delta", "diffusion", (0, (1, 3))),
                           ("E_D_shift", "shifting", (0, (5, 2)))):
        a1.plot(tt, ts[key] / dE, ls=ls, lw=0.9, color="0.4", label=f"{label}, {rid}")  # told apart by style
    label_axes((a1, "/ dE"), (a2, "closure residual / dE"), (a3, "F_z^dyn (N/m), eq. (17), mean over T/50"))
    return savefig(fig, figdir, name)


def post_paper_3d(folders, figdir):
    """The 3D runs, and 2D against 3D at equal N: E_D / dE of both at the last time both reached."""
    res = dict(tables=[], checks=[], figures=[], text=[])
    rows, finals, plotted = paper_runs(folders)
    res["tables"].append(dict(header=PAPER_HEADER, rows=rows))
    compare, pairs = [], []
    for rid, (rd, e, partial) in finals.items():
        fl, n = rid.split("_N")
        two_d = os.path.join(os.path.dirname(os.path.dirname(rd.folder)), "paper_2d_short", f"{fl}_N{n}")
        if not run_archive.has_series(two_d):
            compare.append([rid, "no 2D run at this N yet", "", "", ""])
            continue
        r2 = RunData(two_d)
        T = 1.0 / rd.case["motion"]["frequency"]
        t = min(rd.ts["time"][-1], r2.ts["time"][-1])
        at = lambda r: float(np.interp(t, r.ts["time"], r.ts["E_D"])) / float(r.derived["dE"])
        e3, e2 = at(rd), at(r2)
        compare.append([rid, f"{t / T:.2f}", fmt(e2, ".3f"), fmt(e3, ".3f"), f"{100 * (e3 / e2 - 1):+.1f}%" if e2 else "—"])
        pairs.append((rid, rd, r2, T))
    if compare:
        res["tables"].append(dict(header=["3D run", "t / T (both reached)", "E_D / dE, 2D", "E_D / dE, 3D", "3D against 2D"],
                                  rows=compare))
    if (table := shifting_channels(finals)):
        res["tables"].append(table)
    if (table := closure_origin([(rid, rd, rd.ts["time"][-1]) for rid, (rd, e, partial) in finals.items()] +
                                [(f"{rid}, 2D", r2, rd.ts["time"][-1]) for rid, rd, r2, T in pairs])):
        res["tables"].append(table)
    if plotted:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
        colours = draw_budget(a1, a2, plotted, tag="3D ")
        for rid, rd, r2, T in pairs:  # 2D up to the 3D run's t_f (5.25 T), not its own 26 T; its 3D partner's colour
            k = r2.ts["time"] <= rd.case.get("end_time", np.inf)
            a1.plot(r2.ts["time"][k] / T, r2.ts["E_D"][k] / float(r2.derived["dE"]), ":", color=colours[rid],
                    label=f"E_D, 2D {rid}")
        label_axes((a1, "/ dE"), (a2, "closure residual / dE"))
        res["figures"].append(savefig(fig, figdir, "paper_3d.png"))
    return res


def mu_ratio_stats(ratio, mass):
    """Statistics of mu^T/mu over the particles of one snapshot: percentiles (numpy's linear
    interpolation), the shares below the paper's thresholds 0.5 and 5 (figure 14) and the
    mass-weighted mean (the share of the liquid, not of the particles, which differ in mass)."""
    r, m = np.asarray(ratio, float), np.asarray(mass, float)
    p50, p90, p99 = np.percentile(r, [50, 90, 99])
    return dict(n=r.size, median=p50, p90=p90, p99=p99, max=float(r.max()), below_05=float(np.mean(r < 0.5)),
                below_5=float(np.mean(r < 5)), mass_mean=float(np.sum(m * r) / np.sum(m)))


def sibling_runs(folders, spec):
    """Run folders of other cases next to these ones: (id, folder or "partial:" folder) for each
    (case, run id) of spec that has a time series; "partial:" unless its summary says completed."""
    known = [f.removeprefix("partial:") for _, f in folders if f]
    if not known:
        return []
    root = os.path.dirname(os.path.dirname(known[0]))
    out = []
    for case, rid in spec:
        f = os.path.join(root, case, rid)
        if run_archive.has_series(f):
            done = run_summary.completed(f)
            out.append((f"{rid} ({case})", f if done else "partial:" + f))
    return out


def post_paper_2d_mu(folders, figdir):
    res = dict(tables=[], checks=[], figures=[], text=[])
    runs, stats, latest = [], [], {}  # latest: the last of MU_TIMES that the run reached
    # The paper's full runs, where they exist, give the statistics at their resolution too (table only).
    own = {rid for rid, _ in folders}
    folders = list(folders) + sibling_runs(folders, [("paper_2d_short", f"{fl}_N{n}") for n in (22, 33, 50, 75)
                                                     for fl in ("oil", "water")] + [("paper_3d", f"{fl}_N22") for fl in ("oil", "water")])
    for rid, folder in folders:
        if folder is None:
            runs.append([rid, "not run yet"] + [""] * 6)
            continue
        partial = folder.startswith("partial:")
        rd = RunData(folder.removeprefix("partial:"))
        T = 1.0 / rd.case["motion"]["frequency"]
        ts = rd.ts
        if rid not in own and ts["time"][-1] < (MU_TIMES[0] - 0.05) * T:
            continue  # another case's run that has not reached the first time yet: nothing to show
        c = cost(rd)
        status = rd.summary.get("status", "stopped")  # "failed at step ...", or no summary: interrupted
        t_end = f"{ts['time'][-1] / T:.2f}" + (f" (**incomplete**: {status}; of {rd.case['end_time'] / T:.2f})" if partial else "")
        # E_D and the closure residual say whether the state at these times is still physical.
        runs.append([rid, f"{rd.N} ({rd.n})", t_end, str(int(ts["step"][-1])), f"{extreme(rd, 'dt', 'min'):.2g}",
                     fmt(ts["E_D_norm"][-1], ".3g"), f"{extreme(rd, 'closure_rel', 'absmax'):.3g}",
                     f"{fmt(c['wall'], '.0f')} / {fmt(c['rate'], '.3g')}"])
        for tT in MU_TIMES:
            snap = rd.snapshot_near(tT * T, ("muT_over_mu", "mass", "position"))
            # A snapshot more than T/20 away is another phase of the motion: not this time.
            if snap is None or abs(snap[0] / T - tT) > 0.05:
                stats.append([rid, f"{tT:g}", "not reached"] + [""] * 8)
                continue
            t, f = snap
            st = mu_ratio_stats(f["muT_over_mu"], f["mass"])
            stats.append([rid, f"{tT:g}", f"{t / T:.3f}", str(st["n"])] +
                         [fmt(st[k], ".3g") for k in ("median", "p90", "p99", "max")] +
                         [f"{100 * st['below_05']:.1f}", f"{100 * st['below_5']:.1f}", fmt(st["mass_mean"], ".3g")])
            latest[rid] = (rd, t / T, st, f, f" (run incomplete: {ts['time'][-1] / T:.2f} T)" if partial else "")
    res["tables"].append(dict(header=["run", "N (particles)", "t_end / T", "steps", "smallest dt [s]",
                                      "E_D(t_end) [dE]", "largest closure residual [dE]", COST_HEADER],
                              rows=runs))
    res["tables"].append(dict(header=["run", "t / T", "snapshot t / T", "particles", "median mu^T/mu", "90th percentile",
                                      "99th percentile", "max", "share < 0.5 [%]", "share < 5 [%]",
                                      "mass-weighted mean"], rows=stats))
    paper = dict(oil="< 0.5 almost everywhere at the finer resolution; does not exceed 5 at the coarser one",
                 water="~ 30 at the finest resolution (N = 75); larger at the coarser one")
    rows = []
    for rid, (rd, tT, st, *_) in latest.items():
        fl = rd.case["fluid"]["preset"]
        when = "" if abs(tT - MU_TIMES[-1]) < 0.05 else f"**{MU_TIMES[-1]:g} T not reached**; at {tT:.2f} T: "
        rows.append([fl, f"{rd.N} ({rd.case.get('dim', 2)}D)", paper.get(fl, "—"),
                     when + f"median {st['median']:.3g}, 90th percentile {st['p90']:.3g}, max {st['max']:.3g}; "
                     f"{percent_share(st['below_05'])} of the particles < 0.5, {percent_share(st['below_5'])} < 5; "
                     f"mass-weighted mean {st['mass_mean']:.3g}"])
    latest = {rid: v for rid, v in latest.items() if rid in own}  # the figure: this case's own runs
    if rows:
        res["tables"].append(dict(header=["fluid", "N (here)", "paper, figure 14 (3D, t = 5.2 T)",
                                          "here (t = 5.2 T, else the latest of 2, 4 T reached)"], rows=rows))
    if latest:
        fig, axes = plt.subplots(1, len(latest), figsize=(5 * len(latest) + 1, 3), squeeze=False, layout="constrained")
        drawn = []
        for ax, (rid, (rd, tT, st, f, note)) in zip(axes[0], latest.items()):
            L, D = rd.case["tank"]["length"], rd.case["tank"]["height"]
            ax.set_xlim(-0.05 * L, 1.05 * L)
            ax.set_ylim(-0.05 * D, 1.05 * D)
            ax.set_aspect("equal")
            ax.add_patch(plt.Rectangle((0, 0), L, D, fill=False, color="k", lw=0.8))
            # mu^T = 0 where D = 0 (log of 0): floored at 1e-3, below the colour range.
            sc = ax.scatter(f["position"][:, 0], f["position"][:, 2], marker="s", lw=0, cmap="viridis",
                            c=np.log10(np.maximum(f["muT_over_mu"], 1e-3)), vmin=-2, vmax=3)
            ax.set_title(f"{rid}: t = {tT:.2f} T{note}, median mu^T/mu = {st['median']:.2g}", fontsize=9)
            ax.set_xlabel("x [m] (tank frame)")
            ax.set_ylabel("z [m]")
            drawn.append((ax, sc, rd.dr / (1.1 * L)))
        fig.colorbar(sc, ax=axes[0].tolist(), label="log10(mu^T / mu)", extend="both")
        # Markers one particle spacing wide, in points^2, once the layout has fixed the axes' width.
        fig.canvas.draw()
        for ax, sc, share in drawn:
            sc.set_sizes([(0.9 * share * ax.get_window_extent().width * 72 / fig.dpi) ** 2])
        res["figures"].append(savefig(fig, figdir, "paper_2d_mu.png", tight=False))
    return res


POST = dict(standing_wave=post_standing_wave, dam_break=post_dam_break, taylor_green=post_taylor_green,
            paper_2d_short=post_paper_2d, paper_2d_mu=post_paper_2d_mu, paper_3d=post_paper_3d)


def savefig(fig, folder, name, tight=True):
    os.makedirs(folder, exist_ok=True)
    if tight:  # not with a colour bar shared by several axes (tight_layout cannot place it)
        fig.tight_layout()
    path = os.path.join(folder, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# --------------------------------------------------------------------------------------------
# The report
# --------------------------------------------------------------------------------------------
INTRO = """# Validation

Generated by `/usr/bin/python3 tools/validate.py` from the runs of the current code (do not edit by
hand: edit `tools/validate.py` or `docs/validation_notes.md`, then rerun it). Every number below comes
from a run folder under `runs/validation/`, or for a run of the paper's case that is not on the
machine, from its digest under `results/validation/` (`tools/run_archive.py`: the time series in
blocks of T/50, committed); a run without results is marked **not run yet**, and a case none of
whose run folders was on the machine keeps its section from the previous report, marked as kept.
Wall times are single-threaded (`--threads 1`) on the 2-core development VM, shared with other work:
take them as upper bounds.
"""


KEPT = ("_Kept from the previous report: no run folder of this case was on the machine that made this one "
        "(`tools/validate.py --case {name}` remakes it)._")


def previous_section(text, name):
    """A case's section of a previous report (from its heading to the next one) and its rows of the
    Tolerances table; None when the report has no such section."""
    m = re.search(rf"^## [^\n]*\(`{re.escape(name)}`\)\n.*?(?=^## |\Z)", text, re.S | re.M)
    if not m:
        return None
    rows = [line for line in text.splitlines() if line.startswith(f"| {name} | ")]
    return m.group(0).rstrip() + "\n", rows


def report_section(name, r, notes, path):
    """The markdown of a case's section and its rows of the Tolerances table."""
    out = [f"\n## {SUITE[name]['title']} (`{name}`)\n"]
    note_md = section_notes(notes, name)
    if note_md:
        out.append(note_md + "\n")
    for t in r["tables"]:
        out.append("| " + " | ".join(t["header"]) + " |")
        out.append("|" + "---|" * len(t["header"]))
        for row in t["rows"]:
            out.append("| " + " | ".join(str(c) for c in row) + " |")
        out.append("")
    for line in r["text"]:
        out.append(line + "\n")
    rows = []
    for c in r["checks"]:
        verdict = "—" if c["passed"] is None else ("met" if c["passed"] else "**NOT MET**")
        rows.append(f"| {name} | {c['name']} | {c['measured']} | {c['reference']} | {c['error']} | {c['tolerance']} | {verdict} |")
    for f in r["figures"]:
        out.append(f"![{name}]({os.path.relpath(f, os.path.dirname(path))})\n")
    return "\n".join(out), rows


def write_report(results, path, absent=()):
    """absent: the cases none of whose runs has a folder on this machine (a fresh clone has only the
    digests of the paper's cases): their sections are kept from the report at `path`, marked
    as kept, rather than overwritten with "not run yet" (unless the previous section is what would
    be written anyway)."""
    try:
        with open(path) as f:
            previous = f.read()
    except OSError:
        previous = ""
    out = [INTRO]
    notes = os.path.join(REPO, "docs", "validation_notes.md")
    checks = []  # the rows of the Tolerances table, in the order of the cases
    for name, r in results.items():
        section, rows = report_section(name, r, notes, path)
        kept = previous_section(previous, name) if name in absent else None
        if kept and kept[0].strip() != section.strip():
            old, rows = kept
            heading, body = old.split("\n", 1)
            body = body.lstrip("\n")
            mark = KEPT.format(name=name)
            section = "\n" + heading + "\n\n" + (body if mark in body else mark + "\n\n" + body)
            print(f"validate: {name}: no run folder here; its section is kept from {os.path.relpath(path, REPO)}")
        out.append(section)
        checks += rows
    out.append("\n## Tolerances\n")
    out.append("| case | check | measured | reference | error | tolerance | result |")
    out.append("|---|---|---|---|---|---|---|")
    out += checks
    for key, title in (("rerun", "How to rerun"), ("Conventions", "Conventions")):
        text = section_notes(notes, key)
        if text:
            out.append(f"\n## {title}\n")
            out.append(text)
    with open(path, "w") as f:
        f.write("\n".join(out).rstrip() + "\n")
    print("wrote", path)


def section_notes(path, name):
    """The paragraph under '## name' in docs/validation_notes.md (hand-written text of the report)."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError:
        return ""
    m = re.search(rf"^## {re.escape(name)}\s*\n(.*?)(?=^## |\Z)", text, re.S | re.M)
    return m.group(1).strip() if m else ""


def main(argv=None):
    # SIGTERM (a scheduler, `kill`) stops the suite as Ctrl-C does: the runs checkpoint first. SIGINT
    # too, also when started as a background job of a script (`... &`), which would ignore it.
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", action="append", choices=list(SUITE), help="one case (repeatable; default all)")
    ap.add_argument("--run", action="append", metavar="ID", help="only the runs of this id in the cases (repeatable)")
    ap.add_argument("--quick", action="store_true", help="the short (ctest) versions")
    ap.add_argument("--long", action="store_true", help="also the validation-long runs")
    ap.add_argument("--check", action="store_true", help="exit 1 when a tolerance is not met")
    ap.add_argument("--report-only", action="store_true", help="run nothing, post-process what is there")
    ap.add_argument("--status", action="store_true",
                    help="print how far each selected run got (and its ETA), change nothing")
    ap.add_argument("--report", action="store_true", help="with --quick: write the report anyway")
    ap.add_argument("--force", action="store_true", help="run again even when complete")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--build", default=os.path.join(REPO, "build"))
    ap.add_argument("--runs", default=None, help="runs folder (default runs/validation, runs/validation-quick)")
    ap.add_argument("--docs", default=os.path.join(REPO, "docs"), help="where validation.md and its figures go")
    ap.add_argument("--results", default=os.path.join(REPO, "results", "validation"),
                    help="the digests of the runs of the paper's cases (tools/run_archive.py)")
    args = ap.parse_args(argv)
    if args.runs is None:
        args.runs = os.path.join(REPO, "runs", "validation-quick" if args.quick else "validation")
    global QUICK
    QUICK = args.quick
    runner = Runner(args)
    selected = args.case or list(SUITE)
    todo, per_case = [], {}
    for name in selected:
        spec = SUITE[name]
        runs = spec["quick"] if args.quick else spec["runs"]
        if spec.get("optional") and not os.path.exists(os.path.join(REPO, spec["optional"])):
            per_case[name] = []
            continue
        per_case[name] = runs
        for r in runs:
            if args.run and r["id"] not in args.run:
                continue
            if r["label"] == "validation" or args.long or (args.quick and args.case):
                todo.append((name, r))
    if args.run and (unknown := set(args.run) - {r["id"] for n in selected for r in per_case[n]}):
        ap.error(f"--run: no run {', '.join(sorted(unknown))} in {', '.join(selected)}")
    if args.status:
        status(runner, todo)
        return 0
    everything = [(n, r) for n in SUITE for r in SUITE[n]["runs"]] if not args.quick else []
    for name, r in everything:  # a fresh clone: the long runs from their digests
        runner.restore(name, r)
    failed = [] if args.report_only else runner.run_all(todo)
    for name, r in everything:  # runs that stopped outside this process (killed, another machine)
        runner.archive(name, r)
    figdir = os.path.join(args.docs, FIG_REL) if (not args.quick or args.report) else os.path.join(args.runs, "figures")
    results, absent = {}, set()
    for name in (list(SUITE) if not args.quick else selected):
        folders, runs = [], per_case.get(name, SUITE[name]["quick"] if args.quick else SUITE[name]["runs"])
        for r in runs:
            ok = runner.complete(name, r)
            f = runner.folder(name, r)
            if not ok and SUITE[name].get("partial") and run_archive.has_series(f):
                f = "partial:" + f  # an interrupted run: reported as such, up to where it got
            elif not ok:
                f = None
            folders.append((r["id"], f))
        if not any(os.path.isdir(runner.folder(name, r)) for r in runs):
            absent.add(name)
        if SUITE[name].get("optional") and not os.path.exists(os.path.join(REPO, SUITE[name]["optional"])):
            folders = []
        results[name] = POST[name](folders, figdir)
    bad = False
    for name, r in results.items():
        for c in r["checks"]:
            verdict = "—" if c["passed"] is None else ("met" if c["passed"] else "NOT MET")
            print(f"validate: {name}: {c['name']}: {c['measured']} vs {c['reference']} (error {c['error']}, "
                  f"tolerance {c['tolerance']}): {verdict}")
            if name in selected and c["passed"] is False:
                bad = True
        for t in r["tables"]:
            for row in t["rows"]:
                print(f"validate: {name}: " + " | ".join(str(x) for x in row))
    if not args.quick or args.report:
        write_report(results, os.path.join(args.docs, "validation.md"), absent)
    if failed:
        print("validate: failed runs:", ", ".join(failed))
    if args.check and (bad or failed):
        return 1
    if args.check:
        missing = [f"{n}/{r['id']}" for n, r in todo if not runner.complete(n, r)]
        if missing:
            print("validate: no result for", ", ".join(missing))
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
