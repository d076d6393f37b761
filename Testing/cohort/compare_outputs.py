#!/usr/bin/env python3
"""Compares two cohort runs (DERIV/derivatives/depvr of each), issue 25's "same bytes":
  - byte for byte: every file but those below (transforms, pictures, picks, scenes, the slices'
    sidecars, cohort.tsv, dataset_description.json);
  - JSON with timings (the render sidecars' timings_ms, the register sidecar's seconds): equal
    once those keys are removed, and the render sidecar's parameters.threads (the threads it ran
    with: Snakemake scales a rule's threads down to --cores), every other value kept (compared as
    parsed JSON);
  - not compared: logs/ (timings, host names, Slurm's paths), report.html (shows the timings).
usage: compare_outputs.py A B     exit 1 and the differing files listed when they differ"""
import json
import os
import sys

TIMING_KEYS = {"timings_ms", "seconds"}


def files(root):
    out = set()
    for d, _, names in os.walk(root):
        for n in names:
            rel = os.path.relpath(os.path.join(d, n), root)
            if "/logs/" in "/" + rel or rel == "report.html" or rel.endswith(".tmp"):
                continue
            out.add(rel)
    return out


def strip(v, parent=""):
    if isinstance(v, dict):
        return {k: strip(x, k) for k, x in v.items()
                if k not in TIMING_KEYS and not (parent == "parameters" and k == "threads")}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v


def has_timings(v):
    if isinstance(v, dict):
        return any(k in TIMING_KEYS or has_timings(x) for k, x in v.items())
    if isinstance(v, list):
        return any(has_timings(x) for x in v)
    return False


def main(a, b):
    a, b = (os.path.join(x, "derivatives", "depvr") for x in (a, b))
    fa, fb = files(a), files(b)
    problems = ["only in %s: %s" % (a, f) for f in sorted(fa - fb)] + ["only in %s: %s" % (b, f) for f in sorted(fb - fa)]
    exact = stripped = 0
    for rel in sorted(fa & fb):
        with open(os.path.join(a, rel), "rb") as f:
            x = f.read()
        with open(os.path.join(b, rel), "rb") as f:
            y = f.read()
        if rel.endswith(".json"):
            jx, jy = json.loads(x), json.loads(y)
            if has_timings(jx):
                stripped += 1
                if strip(jx) != strip(jy):
                    problems.append("differs (timings aside): " + rel)
                continue
        exact += 1
        if x != y:
            problems.append("differs: " + rel)
    print("compare_outputs: %d files byte for byte, %d JSON sidecars without their timings" % (exact, stripped))
    for p in problems:
        print("compare_outputs: " + p, file=sys.stderr)
    return 1 if problems or exact == 0 else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
