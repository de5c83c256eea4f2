"""The summary of a run folder (or of its digest): summary.json, which sloshsph writes beside
summary.md with every number of it at full precision; for a folder made before summary.json existed
(the committed digests of older runs), the numbers of summary.md's table."""
import json
import os
import re


def read(folder):
    """{label: value} for every quantity of the summary (the labels of summary.md's rows: "wall time",
    "E_D total", ...; None in the JSON, a non-finite value, reads nan), and "status"; {} when the
    folder has no summary."""
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            j = json.load(f)
    except (OSError, ValueError):
        return _read_markdown(os.path.join(folder, "summary.md"))
    quantities = list(j["quantities"].values()) + list(j.get("spring_mass", {}).get("quantities", {}).values())
    vals = {q["label"]: float("nan") if q["value"] is None else float(q["value"]) for q in quantities}
    vals["status"] = j["status"]
    return vals


def completed(folder):
    return read(folder).get("status", "").startswith("completed")


def _read_markdown(path):
    vals = {}
    try:
        with open(path) as f:
            for line in f:
                m = re.match(r"\|\s*([^|]+?)\s*\|\s*([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?|inf|nan)\s*\|", line)
                if m:
                    vals[m.group(1)] = float(m.group(2))
                if line.startswith("status:"):
                    vals["status"] = line.split(":", 1)[1].strip()
    except OSError:
        pass
    return vals
