#!/usr/bin/env python3
"""The simulation loop against MuJoCo, timed in one run on one machine.

    tools/loop-vs-mujoco.py [--hexapod target/release/hexapod] [--repeat 5]

hexapod: `hexapod simulate scenarios/flight-sim-computed-torque-sine.toml`
(10 s at 1 kHz, computed torque, one RK4 step a tick), its loop's wall time
and split from summary.json. MuJoCo: the same machine exported to MJCF
(`hexapod export mjcf`), held at home by hexapod's static forces, 10 000 RK4
steps of 1 ms with its loops closed by equality constraints and no
controller. The two alternate --repeat times, since a shared virtual
machine's speed drifts by half within a minute; printed are the best of
each, the ratio of the bests and the median of the pairs' ratios, and the
loop's overhead beyond the plant's dynamics and the controller, per tick.
Needs `pip install mujoco`.
"""

import argparse
import json
import subprocess
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "flight-sim-computed-torque-sine.toml"
MODEL = ROOT / "models" / "flight-sim-6-3.toml"


def hexapod_run(exe, out):
    subprocess.run(
        [exe, "simulate", str(SCENARIO), "--out", str(out), "--timeseries", "plots"],
        check=True,
        capture_output=True,
    )
    return json.loads((out / "summary.json").read_text())


def mujoco_setup(exe, tmp):
    xml = tmp / "flight-sim-6-3.xml"
    subprocess.run([exe, "export", "mjcf", str(MODEL), "--out", str(xml)], check=True)
    m = mujoco.MjModel.from_xml_path(str(xml))
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    m.opt.timestep = 1e-3
    home = json.loads(
        subprocess.run(
            [exe, "check", str(MODEL), "--json"], check=True, capture_output=True, text=True
        ).stdout
    )["home"]
    line = json.dumps(
        {
            "position": home["position"],
            "quaternion": home["quaternion"],
            "velocity": [0, 0, 0],
            "angular_velocity": [0, 0, 0],
            "linear_acceleration": [0, 0, 0],
            "angular_acceleration": [0, 0, 0],
        }
    )
    forces = json.loads(
        subprocess.run(
            [exe, "dynamics", "inverse", "--no-friction", str(MODEL)],
            input=line + "\n",
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    )["forces"]
    return m, mujoco.MjData(m), forces, np.asarray(home["position"])


def mujoco_run(m, d, forces):
    mujoco.mj_resetDataKeyframe(m, d, m.key("home").id)
    d.ctrl[:] = forces
    t = time.perf_counter()
    for _ in range(10_000):
        mujoco.mj_step(m, d)
    return time.perf_counter() - t


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--hexapod", default=str(ROOT / "target" / "release" / "hexapod"))
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args()
    runs, mj = [], []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        m, d, forces, home = mujoco_setup(args.hexapod, tmp)
        for _ in range(args.repeat):
            runs.append(hexapod_run(args.hexapod, tmp / "run"))
            mj.append(mujoco_run(m, d, forces))
        drift = float(np.max(np.abs(d.qpos[:3] - home)))
    s = min(runs, key=lambda r: r["wall_time_s"])
    ratios = sorted(b / a["wall_time_s"] for a, b in zip(runs, mj))
    ticks = s["duration_s"] * s["control_hz"]
    t = s["timing"]
    us = lambda x: 1e6 * x / ticks  # noqa: E731
    overhead = s["wall_time_s"] - t["dynamics_s"] - t["controller_s"]
    print(f"hexapod loop, 10 s at 1 kHz: {s['wall_time_s']:.4f} s ({us(s['wall_time_s']):.2f} µs a tick)")
    print(
        f"  dynamics {us(t['dynamics_s']):.2f} µs, controller {us(t['controller_s']):.2f} µs, "
        f"reference {us(t['reference_s']):.2f} µs, sensors {us(t['sensors_s']):.2f} µs, "
        f"recording {us(t['recording_s']):.2f} µs (outside the loop's time)"
    )
    print(f"  overhead beyond dynamics and controller: {us(overhead):.2f} µs a tick")
    print(f"MuJoCo, 10 000 RK4 steps of 1 ms: {min(mj):.4f} s (platform drifted {drift:.1e} m)")
    print(
        f"MuJoCo / hexapod: {min(mj) / s['wall_time_s']:.1f}x of the bests, "
        f"{ratios[len(ratios) // 2]:.1f}x the median pair ({ratios[0]:.1f}–{ratios[-1]:.1f})"
    )


if __name__ == "__main__":
    main()
