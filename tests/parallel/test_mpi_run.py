#!/usr/bin/python3
"""`sloshsph run` under mpirun against one process without it (issue 53): the time series, the
snapshots and the checkpoints' state are the same bytes for 1 to 4 ranks; a checkpoint written on 2
ranks continues on 3 and on 1 as if never interrupted; a rank that dies ends the run and leaves the
last checkpoint intact. Usage: test_mpi_run.py SLOSHSPH MPIEXEC SOURCE_DIR MODE, MODE one of
2d, 3d (the run through the violent phase), restart, fault."""
import filecmp
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sloshsph, mpiexec, source, mode = sys.argv[1:5]
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_mpi_yield_when_idle="1", OMP_WAIT_POLICY="passive")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def sloshsph_cmd(ranks, *args):
    cmd = [sloshsph, *args, "--threads", "1"]
    return cmd if ranks == 0 else [mpiexec, "-np", str(ranks), "--oversubscribe", *cmd]


def run(ranks, *args, expect=0):
    """ranks = 0: one process without mpirun."""
    p = subprocess.run(sloshsph_cmd(ranks, *args), env=env, capture_output=True, text=True)
    if p.returncode != expect:
        print(p.stdout[-3000:], p.stderr[-3000:])
    check(p.returncode == expect, f"{' '.join(args[:2])} on {ranks or 'one process'}: exit {p.returncode} "
                                  f"(expected {expect})")
    return p


def same_outputs(a, b, what):
    """The run's results, byte for byte: the series, every snapshot and the XDMF index."""
    check(filecmp.cmp(f"{a}/timeseries.csv", f"{b}/timeseries.csv", shallow=False), f"{what}: timeseries.csv")
    snaps = sorted(f for f in os.listdir(f"{a}/snapshots"))
    check(snaps == sorted(os.listdir(f"{b}/snapshots")) and len(snaps) > 1, f"{what}: the same snapshot files")
    differ = [f for f in snaps if not filecmp.cmp(f"{a}/snapshots/{f}", f"{b}/snapshots/{f}", shallow=False)]
    check(not differ, f"{what}: snapshots byte for byte (differ: {differ[:3]})")


def checkpoint_state(path):
    with h5py.File(path) as f:
        return {k: f[k][()] for k in f if k.startswith(("r_", "i_"))}


def same_checkpoint_state(a, b, what):
    sa, sb = checkpoint_state(a), checkpoint_state(b)
    check(sa.keys() == sb.keys() and all(np.array_equal(sa[k], sb[k]) for k in sa),
          f"{what}: checkpoint particles (r, u, rho, m, id, order, flags) bit for bit")


case2d = f"{source}/cases/test/paper_2d_lowres.toml"
# The 2D low-resolution case to 2 T: the release at T/2, the first impacts on the lid after T.
set2d = ["--set", "end_time=0.384", "--set", "output.snapshot_interval=0.0384"]
case3d = f"{source}/cases/paper/oil_3d_N22.toml"
# The paper's 3D case at N = 6 (1 440 particles) past its first crest at T.
set3d = ["--set", "resolution.N=6", "--set", "end_time=0.2", "--set", "output.snapshot_interval=0.04",
         "--set", "output.checkpoint_interval=0.1"]

with tempfile.TemporaryDirectory() as tmp:
    if mode in ("2d", "3d"):
        case, sets = (case2d, set2d) if mode == "2d" else (case3d, set3d)
        run(0, "run", case, *sets, "-o", f"{tmp}/one")
        for ranks in (1, 2, 3, 4):
            out = f"{tmp}/p{ranks}"
            # 3 ranks rebalance at every sort (every 25 steps), the others only above the default
            # imbalance of 1.05: the results are the same either way.
            always = ["--rebalance-above", "1"] if ranks == 3 else []
            p = run(ranks, "run", case, *sets, "-o", out, *always)
            check(f"{ranks} rank(s) x 1 thread(s)" in p.stderr, f"{ranks} ranks: the start line names ranks and threads")
            check(ranks == 1 or f"on {ranks} ranks x 1 threads  wall" in p.stderr,
                  f"{ranks} ranks: so does the progress line")
            same_outputs(f"{tmp}/one", out, f"{mode}, {ranks} ranks")
            ckpt = sorted(os.listdir(f"{out}/checkpoints"))[-1]
            same_checkpoint_state(f"{tmp}/one/checkpoints/{ckpt}", f"{out}/checkpoints/{ckpt}", f"{ranks} ranks")
            with open(f"{out}/summary.md") as f:
                check(f"| MPI ranks (processes) | {ranks} |" in f.read(), f"{ranks} ranks: summary.md says so")
            if ranks > 1:
                split = np.genfromtxt(f"{out}/parallel.csv", delimiter=",", names=True)
                sorts = int(split["step"][-1]) // 25  # besides the first split
                rebalances = int(split["rebalances"][-1])
                check(rebalances >= sorts if always else 1 <= rebalances < sorts,
                      f"{ranks} ranks: {rebalances} rebalances in {sorts} sorts")
            # The ranks wrote each file together (parallel HDF5): row i is particle i.
            last = sorted(f for f in os.listdir(f"{out}/snapshots") if f.endswith(".h5"))[-1]
            with h5py.File(f"{out}/snapshots/{last}") as f:
                check(np.array_equal(f["id"][()], np.arange(f["id"].shape[0])), f"{ranks} ranks: snapshot rows in id order")
            with h5py.File(f"{out}/checkpoints/{ckpt}") as f:
                check(np.array_equal(f["i_id"][()], np.arange(f["i_id"].shape[0])),
                      f"{ranks} ranks: checkpoint rows in id order")
    elif mode == "restart":
        run(0, "run", case2d, *set2d, "-o", f"{tmp}/one")
        # Stopped as by a signal at step 900 (of about 2 600) on 2 ranks, continued on 3 and on 1.
        run(2, "run", case2d, *set2d, "-o", f"{tmp}/two", "--signal-at-step", "900", expect=75)
        shutil.copytree(f"{tmp}/two", f"{tmp}/two_b")
        run(3, "restart", f"{tmp}/two")
        same_outputs(f"{tmp}/one", f"{tmp}/two", "written on 2 ranks, continued on 3")
        run(0, "restart", f"{tmp}/two_b")
        same_outputs(f"{tmp}/one", f"{tmp}/two_b", "written on 2 ranks, continued on one process")
        # And the other way: written by one process, continued on 4 ranks.
        run(0, "run", case2d, *set2d, "-o", f"{tmp}/solo", "--signal-at-step", "1500", expect=75)
        run(4, "restart", f"{tmp}/solo")
        same_outputs(f"{tmp}/one", f"{tmp}/solo", "written by one process, continued on 4 ranks")
    elif mode == "fault":
        run(0, "run", case2d, *set2d, "-o", f"{tmp}/one")
        sets = [*set2d, "--set", "output.checkpoint_interval=0.1"]
        p = subprocess.run(sloshsph_cmd(3, "run", case2d, *sets, "-o", f"{tmp}/dead", "--fault-at-step", "1200"),
                           env=env, capture_output=True, text=True)
        check(p.returncode != 0, f"a rank killed in step 1200: mpirun fails (exit {p.returncode})")
        check("signal 9" in p.stderr or "Killed" in p.stderr or "killed" in p.stderr,
              "mpirun says a process was killed")
        ckpts = sorted(os.listdir(f"{tmp}/dead/checkpoints"))
        check(len(ckpts) >= 1 and not any(c.endswith(".tmp") for c in ckpts), f"checkpoints left: {ckpts}")
        # The last one is intact: the run continues from it, on 2 ranks, to the same bytes.
        run(2, "restart", f"{tmp}/dead")
        same_outputs(f"{tmp}/one", f"{tmp}/dead", "continued after a rank died")
        # A blow-up (the sound step 4 times too long, no diffusion bound): every rank fails at the
        # same step with exit 3, and the series and the snapshot of the failed state are one
        # process's, byte for byte.
        blow = ["--set", "scheme.cfl_sound=4", "--set", "scheme.cfl_diffusion=0", "--set", "end_time=0.3", "--force"]
        run(0, "run", case2d, *blow, "-o", f"{tmp}/blow1", expect=3)
        p = run(3, "run", case2d, *blow, "-o", f"{tmp}/blow3", expect=3)
        same_outputs(f"{tmp}/blow1", f"{tmp}/blow3", "a blow-up on 3 ranks")
    else:
        sys.exit(f"unknown mode {mode}")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
