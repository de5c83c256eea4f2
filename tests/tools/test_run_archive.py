#!/usr/bin/python3
"""Tests of tools/run_archive.py (the committed digests of validation-long runs) on a synthetic
run folder with known answers: the blocks, the whole-series reductions they keep, the cut at the
checkpoint, restore and the join with the steps of a restart, the condensed run.log, the
snapshots kept, and that the same run gives the same bytes. Usage: test_run_archive.py REPO"""
import filecmp
import json
import os
import sys
import tempfile

import h5py
import numpy as np

repo = sys.argv[1]
sys.path.insert(0, os.path.join(repo, "tools"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402
import run_archive as ra  # noqa: E402
from validation import common  # noqa: E402

T = 1.0  # s, the period: blocks of T / 50 = 0.02 s
DT = 0.003  # s, one step; 7 steps fill two blocks and part of a third, and so on
N_STEPS = 400  # t = 0 .. 1.197 s; the restart goes on to 420


def series(steps):
    """Rows of a synthetic series: P_shift = t (its trapezoid is exact: t^2 / 2), closure_rel
    with its largest |value| (-0.5) at step 123, wc_ratio smallest (1.5) at step 250."""
    t = steps * DT
    closure = 1e-3 * np.sin(t)
    closure[steps == 123] = -0.5
    wc = 10 + t
    wc[steps == 250] = 1.5
    return dict(time=t, step=steps.astype(float), dt=DT + 0 * t, E_D=t ** 2, closure_rel=closure, P_shift=t,
                P_shift_mass=2 * t, P_shift_pot=0 * t + 0.25, F_z_dyn=(-1.0) ** steps, wc_ratio=wc, max_speed=1 + 0 * t)


def write_series(path, cols, header=True, mode="w"):
    with open(path, mode) as f:
        if header:
            f.write(",".join(cols) + "\n")
        for i in range(len(cols["time"])):
            f.write(",".join(repr(float(c[i])) for c in cols.values()) + "\n")


def write_checkpoint(path, step):
    with h5py.File(path, "w") as h:
        h["names_scalar"] = np.frombuffer(b"step\ntime\n", dtype=np.uint8)
        h["scalars"] = np.array([float(step), step * DT])


with tempfile.TemporaryDirectory() as tmp:
    run = os.path.join(tmp, "runs", "oil_N22")
    os.makedirs(os.path.join(run, "checkpoints"))
    os.makedirs(os.path.join(run, "snapshots"))
    with open(os.path.join(run, "case.toml"), "w") as f:
        f.write('name = "x"\ndim = 2\nend_time = 2.0\n[resolution]\nN = 22\n[motion]\nfrequency = 1.0\n')
    with open(os.path.join(run, "derived.toml"), "w") as f:
        f.write("dr = 0.001\nn_fluid = 100\ndE = 2.0\n")
    with open(os.path.join(run, "validate.key"), "w") as f:
        json.dump(dict(case="x"), f)
    with open(os.path.join(run, "run.log"), "w") as f:
        f.write("$ sloshsph run x.toml --threads 1\nbanner\nwarning: t = 0.1 s: ratio 9.5\r"
                "t = 0.1 / 2 s  step 33  dt = 3e-3 s  wall 10.0 s  ETA 1 s\rwarning: t = 0.2 s: ratio 8.5\r"
                "t = 0.6 / 2 s  step 200  dt = 3e-3 s  wall 20.0 s  ETA 1 s\nstopped by a signal\n"
                "$ sloshsph restart x --threads 2\nt = 1.2 / 2 s  step 399  dt = 3e-3 s  wall 30.0 s  ETA 1 s\n")
    full = series(np.arange(N_STEPS))
    write_series(os.path.join(run, "timeseries.csv"), full)
    ckpt_step = 300
    write_checkpoint(os.path.join(run, "checkpoints", "checkpoint_00000000.h5"), 150)
    write_checkpoint(os.path.join(run, "checkpoints", "checkpoint_00000001.h5"), ckpt_step)
    with open(os.path.join(run, "checkpoints", "checkpoint_00000002.h5"), "wb") as f:
        f.write(b"cut short")  # a checkpoint being written: the one before it is taken
    for i, ts in enumerate((0.3, 0.5, 0.7)):
        with h5py.File(os.path.join(run, "snapshots", f"snap_{i:06d}.h5"), "w") as h:
            h.attrs["time"] = ts
            h["position"] = np.full((4, 3), ts)
            h["mass"] = np.ones(4)
            h["muT_over_mu"] = np.arange(4.0)
            h["velocity"] = np.zeros((4, 3))

    # Blocks of the whole series: 0.02 s wide; state at the block's last step, powers as means.
    blocks = ra.make_blocks(ra.read_csv(os.path.join(run, "timeseries.csv")), T / ra.BLOCKS_PER_PERIOD)
    k = np.floor(full["time"] / 0.02 + 1e-9)
    check(len(blocks["time"]) == len(np.unique(k)), f"one row a block: {len(blocks['time'])} vs {len(np.unique(k))}")
    last = full["step"][k == k[-1]]
    check(blocks["step"][-1] == N_STEPS - 1 and abs(blocks["F_z_dyn"][-1] - np.mean((-1.0) ** last)) < 1e-15,
          f"the last block: step {blocks['step'][-1]}, F_z_dyn mean {blocks['F_z_dyn'][-1]}")
    t_end = full["time"][-1]
    check(abs(blocks["int_P_shift"][-1] - t_end ** 2 / 2) < 1e-12, f"int P_shift {blocks['int_P_shift'][-1]} vs t^2/2")
    check(blocks["closure_rel__absmax"][-1] == 0.5 and blocks["wc_ratio__min"][-1] == 1.5
          and blocks["dt__min"][-1] == DT, "running extrema at the last block")
    i123 = np.searchsorted(blocks["step"], 123)
    check(blocks["closure_rel__absmax"][i123 - 1] < 0.01 and blocks["closure_rel__absmax"][i123] == 0.5,
          "the running |closure| maximum steps up in the block of step 123")

    # The digest of the unfinished run ends where its newest readable checkpoint (step 300) begins.
    dest = os.path.join(tmp, "results", "oil_N22")
    ra.archive(run, dest, T, complete=False, snapshot_times=(0.3, 0.69, 1.0))
    with open(os.path.join(dest, "ARCHIVE.json")) as f:
        meta = json.load(f)
    check(meta["checkpoint"] == "checkpoint_00000001.h5" and meta["step"] == ckpt_step - 1
          and meta["source"] == [N_STEPS - 1, "checkpoint_00000002.h5"], f"ARCHIVE.json: {meta}")
    check(sorted(os.listdir(os.path.join(dest, "checkpoints"))) == ["checkpoint_00000001.h5.gz"], "only that checkpoint kept")
    check(meta["snapshots"] == ["snap_000000.h5", "snap_000002.h5"], f"snapshots within T/20 of 0.3, 0.69: {meta['snapshots']}")
    with h5py.File(os.path.join(dest, "snapshots", "snap_000002.h5")) as h:
        check(sorted(h) == ["mass", "muT_over_mu", "position"] and h["position"].dtype == np.float32
              and h.attrs["time"] == 0.7, "a kept snapshot: its time and three float32 fields")
    log = open(os.path.join(dest, "run.log")).read()
    check(log.count("warning") == 1 and "step 200" in log and "step 33 " not in log and log.count("$ ") == 2,
          f"condensed run.log: one of each message, the last progress line of each sitting:\n{log}")
    check(not ra.stale(run, dest, complete=False), "a fresh digest is not stale")
    # The run goes on past its digest but writes no checkpoint: the digest would be the same, not stale.
    write_series(os.path.join(run, "timeseries.csv"), series(np.arange(N_STEPS, N_STEPS + 5)), header=False, mode="a")
    check(not ra.stale(run, dest, complete=False), "a run gone on without a new checkpoint is not stale")
    write_checkpoint(os.path.join(run, "checkpoints", "checkpoint_00000003.h5"), N_STEPS)
    check(ra.stale(run, dest, complete=False), "a run with a new checkpoint is stale")
    os.remove(os.path.join(run, "checkpoints", "checkpoint_00000003.h5"))
    write_series(os.path.join(run, "timeseries.csv"), full)  # back to the digested folder
    digest_bytes = open(os.path.join(dest, ra.BLOCKS + ".gz"), "rb").read()
    ra.archive(run, dest, T, complete=False, snapshot_times=(0.3, 0.69, 1.0))
    check(open(os.path.join(dest, ra.BLOCKS + ".gz"), "rb").read() == digest_bytes, "the same run, the same bytes")

    # The digest reads in place (no restore) as the restored folder does: the same blocks, reductions.
    rd = common.RunData(dest)
    check(rd.ts["step"][-1] == ckpt_step - 1 and common.extreme(rd, "closure_rel", "absmax") == 0.5
          and common.extreme(rd, "wc_ratio", "min") == 1.5, "a digest read in place")
    for what, f in (("extremum", lambda: common.extreme(rd, "E_D", "max")),
                    ("integral", lambda: common.integral(rd, "F_z_dyn"))):
        try:
            f()
            check(False, f"an {what} that the digest does not carry is refused, not taken from the block ends")
        except ValueError as e:
            check("keeps no" in str(e), f"the refusal names what is missing: {e}")

    # Restore on another machine, then a restart writes the steps from the checkpoint's on.
    other = os.path.join(tmp, "other", "oil_N22")
    check(ra.restore(dest, other), "restored")
    check(not ra.restore(dest, other), "not over a folder that has a series")
    check(not ra.stale(other, dest, complete=False), "a restored folder that has not run on is not stale")
    check(filecmp.cmp(os.path.join(run, "checkpoints", "checkpoint_00000001.h5"),
                      os.path.join(other, "checkpoints", "checkpoint_00000001.h5"), shallow=False), "checkpoint restored")
    rd = common.RunData(other)
    check(rd.ts["step"][-1] == ckpt_step - 1 and common.extreme(rd, "closure_rel", "absmax") == 0.5,
          "a restored run reads: blocks up to the checkpoint, the largest |closure| of the whole past")
    with open(os.path.join(other, "run.log"), "a") as f:
        f.write("$ sloshsph restart other --threads 2\nt = 1.2 / 2 s  step 399  dt = 3e-3 s  wall 12.0 s  ETA 1 s\n")
    write_series(os.path.join(other, "timeseries.csv"), series(np.arange(ckpt_step, N_STEPS + 20)))
    t_end = (N_STEPS + 19) * DT
    check(ra.stale(other, dest, complete=False), "a run that went on is stale")
    rd = common.RunData(other)
    check(rd.ts["step"][-1] == N_STEPS + 19 and abs(rd.ts["E_D"][-1] - t_end ** 2) < 1e-12, "joined series")
    check(common.extreme(rd, "wc_ratio", "min") == 1.5 and common.extreme(rd, "dt", "min") == DT,
          "extrema over the blocks and the steps after them")
    # The integral misses only the step from 299 to 300, between the blocks and the new rows.
    gap = ((ckpt_step * DT) ** 2 - ((ckpt_step - 1) * DT) ** 2) / 2
    check(abs(common.integral(rd, "P_shift") - (t_end ** 2 / 2 - gap)) < 1e-12,
          f"integral over the join: {common.integral(rd, 'P_shift')} vs {t_end ** 2 / 2 - gap}")
    c = common.cost(rd)
    check(c["sittings"] == 3 and c["wall"] == 20.0 + 30.0 + 12.0, f"cost over the sittings of both machines: {c}")

    # Without a digest, reductions come from the full series as before.
    rd = common.RunData(run)
    t_end = (N_STEPS - 1) * DT
    check(common.extreme(rd, "closure_rel", "absmax") == 0.5
          and abs(common.integral(rd, "P_shift_mass") - t_end ** 2) < 1e-12, "the full series' own reductions")

    # A complete run: its digest is stale once the run is made again (new code: another summary.md),
    # not while the folder is the one digested or one restored from the digest.
    with open(os.path.join(run, "summary.md"), "w") as f:
        f.write("status: completed\n| wall time | 20.0 | s |\n")
    done = os.path.join(tmp, "results", "oil_N22_done")
    ra.archive(run, done, T, complete=True, snapshot_times=())
    check(not ra.stale(run, done, complete=True), "a complete run just digested is not stale")
    again = os.path.join(tmp, "again", "oil_N22")
    check(ra.restore(done, again) and not ra.stale(again, done, complete=True), "nor one restored from it")
    with open(os.path.join(run, "summary.md"), "w") as f:
        f.write("status: completed\n| wall time | 21.5 | s |\n")
    check(ra.stale(run, done, complete=True), "a complete run made again is stale")

finish()
