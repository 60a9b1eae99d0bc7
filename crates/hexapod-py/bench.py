"""Speed of the Python calls: python bench.py (from this folder, with the
package installed). Prints the figures docs/performance.md records."""

import sys
import time
from pathlib import Path

import numpy as np

import hexapod

sys.path.insert(0, str(Path(__file__).parent / "tests"))
from conftest import model_path, poses_near_home  # noqa: E402


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


m = hexapod.Model.load(model_path("flight-sim-6-3"))
n = 1_000_000
position, quaternion = poses_near_home(m, n, seed=1)
ik = best(lambda: m.ik(position, quaternion), 5)
joints = m.ik(position, quaternion)
fk = best(lambda: m.fk(joints), 3)
p, q = m.home
calls = 200_000
one = best(lambda: [m.ik(p, q) for _ in range(calls)], 3) / calls
print(f"ik, {n} poses: {ik:.3f} s ({ik / n * 1e9:.0f} ns a pose)")
print(f"fk from home, {n} poses: {fk:.3f} s ({fk / n * 1e6:.2f} µs a pose)")
print(f"ik of one pose, a call: {one * 1e6:.2f} µs")
