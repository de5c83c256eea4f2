"""Digests of the run folders of the paper's cases (tools/validate.py: paper_2d_short, paper_2d_mu,
paper_3d; validation-long or not), committed under results/validation/<case>/<run>/.

A run folder (runs/validation/...) is not committed: it holds every step's time series (about
1 KB a step, 100 MB for one 2D run of the paper's case), the snapshots and the checkpoints. A
machine without it could neither regenerate docs/validation.md nor continue an unfinished run.
The digest keeps what the report and a restart need, in a few MB:

- case.toml, derived.toml, validate.key, summary.md, summary.json: copied;
- run.log: the `$ command` line, the last progress line and the messages of each sitting (the
  cost over sittings, validate.cost, needs no more);
- timeseries.blocks.csv.gz: the time series in blocks of T/50 (the plots' bin width): state columns
  at the block's last step, powers and loads (P_*, F_z*) as the block's mean over its steps, plus
  running columns that keep the whole-series reductions exact: `<col>__absmax`, `__min`, `__max`
  (EXTREMA) and `int_<P>`, the trapezoidal integral of P from t = 0 (INTEGRALS);
- snapshots near the times of MU_TIMES (position, mass, muT_over_mu; float32);
- an unfinished run's latest checkpoint (gzipped), and the blocks cut at its step, so that
  `tools/validate.py --long` continues it (`sloshsph restart` appends to a new timeseries.csv).

A folder restored from a digest has timeseries.blocks.csv (up to the checkpoint) and, once it
runs on, timeseries.csv (the steps after it); read_series() joins the two and reductions()
combines their extrema and integrals. Signs and units are those of timeseries.columns.md.
"""
import glob
import gzip
import json
import os
import re
import shutil

import h5py
import numpy as np

BLOCKS_PER_PERIOD = 50
EXTREMA = dict(closure_rel="absmax", dt="min", wc_ratio="min", max_speed="max", dt_lambda_d="max")
INTEGRALS = ("P_shift", "P_shift_mass", "P_shift_pot")
SNAPSHOT_FIELDS = ("position", "mass", "muT_over_mu")
COPIED = ("case.toml", "derived.toml", "validate.key", "summary.md", "summary.json", "timeseries.columns.md")
BLOCKS = "timeseries.blocks.csv"


def is_power(name):
    """Columns that are rates or loads at one instant: a block keeps their mean, not one sample."""
    return name.startswith("P_") or name.startswith("F_z")


def read_csv(path):
    """A time series (timeseries.csv, or blocks, gzipped or not) as a structured array, one row a
    step; a restart may repeat steps: the last row of each step is kept."""
    ts = np.genfromtxt(path, delimiter=",", names=True, comments="#", invalid_raise=False)  # a row being written
    ts = np.atleast_1d(ts)
    _, last = np.unique(ts["step"][::-1], return_index=True)
    return ts[::-1][last]


def _running(values, kind):
    f = dict(absmax=np.maximum, max=np.maximum, min=np.minimum)[kind]
    return f.accumulate(np.abs(values) if kind == "absmax" else values)


def _combine(kind, a, b):
    return max(a, b) if kind in ("absmax", "max") else min(a, b)


def reductions(full, blocks):
    """Whole-series reductions of a run from its blocks (or None) and the steps after them (full,
    or None): {"<col>__<kind>": extremum} for EXTREMA and {"int_<P>": integral over t} for
    INTEGRALS. Columns missing from the series are left out."""
    out = {}
    names = set(full.dtype.names if full is not None else ()) | set(blocks.dtype.names if blocks is not None else ())
    for col, kind in EXTREMA.items():
        key = f"{col}__{kind}"
        vals = []
        if blocks is not None and key in blocks.dtype.names:
            vals.append(float(blocks[key][-1]))
        if full is not None and col in full.dtype.names and len(full):
            vals.append(float(_running(full[col], kind)[-1]))
        if vals:
            out[key] = vals[0] if len(vals) == 1 else _combine(kind, *vals)
    for p in INTEGRALS:
        key = f"int_{p}"
        if p not in names and key not in names:
            continue
        total = float(blocks[key][-1]) if blocks is not None and key in blocks.dtype.names else 0.0
        if full is not None and p in full.dtype.names and len(full) > 1:
            total += float(np.sum(0.5 * (full[p][1:] + full[p][:-1]) * np.diff(full["time"])))
        out[key] = total
    return out


def make_blocks(full, width, start=None):
    """The rows of `full` in blocks of `width` seconds (block k: k width <= t < (k + 1) width), as a
    dict of columns; `start` (the reductions of the series before `full`) carries the running
    columns on."""
    k = np.floor(full["time"] / width + 1e-9).astype(np.int64)
    ends = np.r_[np.nonzero(np.diff(k))[0], len(k) - 1]
    starts = np.r_[0, ends[:-1] + 1]
    counts = ends - starts + 1
    cols = {}
    for name in full.dtype.names:
        if is_power(name):
            cols[name] = np.add.reduceat(full[name], starts) / counts
        else:
            cols[name] = full[name][ends]
    start = start or {}
    for col, kind in EXTREMA.items():
        if col not in full.dtype.names:
            continue
        run = _running(full[col], kind)[ends]
        key = f"{col}__{kind}"
        cols[key] = np.array([_combine(kind, start[key], v) for v in run]) if key in start else run
    for p in INTEGRALS:
        if p not in full.dtype.names:
            continue
        inc = np.r_[0.0, np.cumsum(0.5 * (full[p][1:] + full[p][:-1]) * np.diff(full["time"]))]
        cols[f"int_{p}"] = start.get(f"int_{p}", 0.0) + inc[ends]
    return cols


def has_series(folder):
    """The run folder has a time series: its own, or the blocks of a digest."""
    return any(os.path.exists(os.path.join(folder, n)) for n in ("timeseries.csv", BLOCKS))


def read_series(folder):
    """(series, blocks, full): the time series of a run folder as one structured array (blocks,
    then the steps after them), and its two parts (each None when absent). `folder` may also be a
    digest (results/validation/...), read in place from its gzipped blocks."""
    full_path, blocks_path = os.path.join(folder, "timeseries.csv"), os.path.join(folder, BLOCKS)
    if not os.path.exists(blocks_path):
        blocks_path += ".gz"
    full = read_csv(full_path) if os.path.exists(full_path) else None
    blocks = read_csv(blocks_path) if os.path.exists(blocks_path) else None
    if blocks is None:
        return full, None, full
    if full is not None:
        full = full[full["step"] > blocks["step"][-1]]
    if full is None or not len(full):
        return blocks, blocks, None
    names = [n for n in full.dtype.names if n in blocks.dtype.names]
    joined = np.empty(len(blocks) + len(full), dtype=[(n, float) for n in names])
    for n in names:
        joined[n] = np.r_[blocks[n], full[n]]
    return joined, blocks, full


def _condensed_log(text):
    """run.log cut to what the cost and a reader need: per sitting, its `$` line, its messages
    (lines that are not progress), deduplicated, and its last progress line."""
    out = []
    for seg in re.split(r"^(?=\$ )", text, flags=re.M):
        if not seg.strip():
            continue
        lines = re.split(r"[\r\n]+", seg)
        progress = [ln for ln in lines if re.match(r"\s*t = .* step \d+ .*wall [0-9.]+ s", ln)]
        seen, messages = set(), []
        for ln in lines:
            ln = ln.strip()
            key = re.sub(r"[-+0-9.e]+", "#", ln)
            if ln and not re.match(r"t = .* step \d+ ", ln) and key not in seen:
                seen.add(key)
                messages.append(ln)
        out += messages + ([progress[-1].strip()] if progress else [])
    return "\n".join(out) + "\n"


def _latest_checkpoint(folder):
    """(path, step) of the newest checkpoint that reads (the solver checks its checksum on
    restart and falls back the same way); (None, None) when there is none."""
    for path in reversed(sorted(glob.glob(os.path.join(folder, "checkpoints", "checkpoint_*.h5")))):
        try:
            with h5py.File(path, "r") as h:
                names = bytes(h["names_scalar"][:]).decode().split()
                return path, int(h["scalars"][:][names.index("step")])
        except (OSError, KeyError, ValueError):
            continue  # being written, or cut short: the one before it
    return None, None


def _snapshot_times(folder):
    out = []
    for f in sorted(glob.glob(os.path.join(folder, "snapshots", "snap_*.h5"))):
        try:
            with h5py.File(f, "r") as h:
                out.append((float(h.attrs["time"]), f))
        except (OSError, KeyError):
            continue
    return out


def _gzip(src, dst):
    """gzip with mtime 0: the same file gives the same bytes (no change for git)."""
    with open(src, "rb") as f, open(dst, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0) as z:
        shutil.copyfileobj(f, z)


def archive(folder, dest, period, complete, snapshot_times=()):
    """Writes the digest of run folder `folder` to `dest` (replacing it). `period`: the block width
    is period / BLOCKS_PER_PERIOD; `complete`: the run finished (no checkpoint kept);
    snapshot_times: the times (s) whose nearest snapshots (within period / 20) are kept."""
    series, blocks, full = read_series(folder)
    if series is None:
        return None
    ckpt, ckpt_step = (None, None) if complete else _latest_checkpoint(folder)
    if ckpt is not None:  # the digest ends where a restart begins
        if blocks is not None:
            blocks = blocks[blocks["step"] < ckpt_step]
        if full is not None:
            full = full[full["step"] < ckpt_step]
    width = period / BLOCKS_PER_PERIOD
    parts = []
    if blocks is not None and len(blocks):
        parts.append({n: blocks[n] for n in blocks.dtype.names})
    if full is not None and len(full):
        parts.append(make_blocks(full, width, reductions(None, blocks) if blocks is not None and len(blocks) else None))
    if not parts:
        return None
    names = [n for n in parts[-1] if all(n in p for p in parts)]
    tmp = dest + ".new"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(os.path.join(tmp, "snapshots"))
    rows = np.column_stack([np.concatenate([p[n] for p in parts]) for n in names])
    with open(os.path.join(tmp, BLOCKS + ".gz"), "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0) as z:
        z.write((",".join(names) + "\n").encode())
        np.savetxt(z, rows, delimiter=",", fmt="%.10g")
    for name in COPIED:
        if os.path.exists(os.path.join(folder, name)):
            shutil.copy2(os.path.join(folder, name), tmp)
    with open(os.path.join(folder, "run.log"), errors="replace") as f:
        log = f.read()
    with open(os.path.join(tmp, "run.log"), "w") as f:
        f.write(_condensed_log(log))
    snaps = _snapshot_times(folder)
    kept = []
    for t in snapshot_times:
        if not snaps:
            break
        ts, path = min(snaps, key=lambda s: abs(s[0] - t))
        if abs(ts - t) > period / 20 or path in kept:
            continue
        kept.append(path)
        with h5py.File(path, "r") as src, h5py.File(os.path.join(tmp, "snapshots", os.path.basename(path)), "w") as dst:
            for k, v in src.attrs.items():
                dst.attrs[k] = v
            for field in SNAPSHOT_FIELDS:
                if field in src:
                    dst.create_dataset(field, data=src[field][:].astype(np.float32), compression="gzip")
    if ckpt is not None:
        os.makedirs(os.path.join(tmp, "checkpoints"))
        _gzip(ckpt, os.path.join(tmp, "checkpoints", os.path.basename(ckpt) + ".gz"))
    with open(os.path.join(tmp, "ARCHIVE.json"), "w") as f:
        json.dump(dict(t_end=float(rows[-1, names.index("time")]), step=int(rows[-1, names.index("step")]),
                       source=_source(folder),
                       complete=bool(complete), checkpoint=os.path.basename(ckpt) if ckpt else None,
                       block_width_s=width, snapshots=[os.path.basename(p) for p in kept]), f, indent=1)
    shutil.rmtree(dest, ignore_errors=True)
    os.makedirs(os.path.dirname(dest), exist_ok=True)
    os.rename(tmp, dest)
    return dest


def restore(dest, folder):
    """Makes run folder `folder` from the digest `dest`, unless the folder already has a time
    series. Returns True when it did."""
    if not os.path.exists(os.path.join(dest, BLOCKS + ".gz")):
        return False
    if has_series(folder):
        return False
    os.makedirs(folder, exist_ok=True)
    for name in COPIED + ("run.log",):
        if os.path.exists(os.path.join(dest, name)):
            shutil.copy2(os.path.join(dest, name), folder)
    for sub in ("snapshots", "checkpoints"):
        files = glob.glob(os.path.join(dest, sub, "*.h5")) + glob.glob(os.path.join(dest, sub, "*.h5.gz"))
        if files:
            os.makedirs(os.path.join(folder, sub), exist_ok=True)
        for f in files:
            if f.endswith(".gz"):
                with gzip.open(f, "rb") as src, open(os.path.join(folder, sub, os.path.basename(f)[:-3]), "wb") as dst:
                    shutil.copyfileobj(src, dst)
            else:
                shutil.copy2(f, os.path.join(folder, sub))
    with gzip.open(os.path.join(dest, BLOCKS + ".gz"), "rt") as src, open(os.path.join(folder, BLOCKS), "w") as dst:
        shutil.copyfileobj(src, dst)
    return True


def _read(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return None


def _last_step(folder):
    """The last step of a run folder's series, from the end of its files (without reading them)."""
    for name in ("timeseries.csv", BLOCKS):
        try:
            with open(os.path.join(folder, name), "rb") as f:
                f.seek(max(0, os.path.getsize(f.name) - 20000))
                text = f.read().decode(errors="replace")
            lines = [ln for ln in text.splitlines() if ln and ln[0].isdigit()]
            if not text.endswith("\n"):
                lines = lines[:-1]  # a row being written
            return int(float(lines[-1].split(",")[1]))
        except (OSError, IndexError, ValueError):
            continue
    return None


def _source(folder):
    """What a digest was made from: the folder's last step and newest checkpoint."""
    ckpts = sorted(glob.glob(os.path.join(folder, "checkpoints", "checkpoint_*.h5")))
    return [_last_step(folder), os.path.basename(ckpts[-1]) if ckpts else None]


def stale(folder, dest, complete):
    """True when the run folder got further than its digest (or there is no digest), or is a complete
    run made again (its summary.md, wall time included, differs). A folder restored from the digest
    and not run on is not; nor is an unfinished run that went on without a new checkpoint, since its
    digest ends at that checkpoint and would be written again byte for byte."""
    step = _last_step(folder)
    if step is None:
        return False
    try:
        with open(os.path.join(dest, "ARCHIVE.json")) as f:
            a = json.load(f)
    except (OSError, ValueError):
        return True
    if complete:  # newly complete, or a complete run made again (new code: its summary differs)
        return not a["complete"] or _read(os.path.join(folder, "summary.md")) != _read(os.path.join(dest, "summary.md"))
    newest = _source(folder)[1]
    return step > a["step"] and (newest is None or newest != a["source"][1])
