#!/usr/bin/env python3
"""Compare every run's summary.json figures of two report folders.

    tools/compare-summaries.py BEFORE_DIR AFTER_DIR [--rel 1e-9] [--skip-prefix cueing-]

Every number must agree to the relative tolerance (absolute below 1e-300);
wall times and the timing split are left out, since they measure the
machine, not the run. Prints each difference and exits 1 if there is any.
"""

import argparse
import json
import math
import sys
from pathlib import Path

TIMING_KEYS = {"wall_time_s", "timing", "step_times", "step_time_s", "realtime"}


def walk(a, b, path, rel, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in TIMING_KEYS or "step_time" in k or "solve_time" in k or k.endswith("_wall_s"):
                continue
            if k not in a or k not in b:
                out.append(f"{path}.{k}: only in {'after' if k in b else 'before'}")
                continue
            walk(a[k], b[k], f"{path}.{k}", rel, out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} items before, {len(b)} after")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, f"{path}[{i}]", rel, out)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if math.isnan(a) and math.isnan(b):
            return
        scale = max(abs(a), abs(b))
        if abs(a - b) > rel * scale and scale > 1e-300:
            out.append(f"{path}: {a!r} before, {b!r} after")
    elif a != b:
        out.append(f"{path}: {a!r} before, {b!r} after")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("before", type=Path)
    p.add_argument("after", type=Path)
    p.add_argument("--rel", type=float, default=1e-9)
    p.add_argument("--skip-prefix", action="append", default=[])
    args = p.parse_args()
    before = {f.relative_to(args.before): f for f in args.before.rglob("summary.json")}
    after = {f.relative_to(args.after): f for f in args.after.rglob("summary.json")}
    problems = []
    compared = 0
    for name in sorted(set(before) | set(after)):
        if any(str(name).startswith(s) for s in args.skip_prefix):
            continue
        if name not in before or name not in after:
            problems.append(f"{name}: only {'after' if name in after else 'before'}")
            continue
        out = []
        walk(json.loads(before[name].read_text()), json.loads(after[name].read_text()), "", args.rel, out)
        compared += 1
        problems += [f"{name}{line}" for line in out]
    for line in problems:
        print(line)
    print(f"{compared} summaries compared, {len(problems)} differences")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
