"""`hexapod.simulate` gives the summary `hexapod simulate` writes, and the
time series of every column."""

import json
from pathlib import Path

import numpy as np
import pytest

import hexapod
from conftest import ROOT


def scenario(tmp_path, duration=1.0):
    text = (ROOT / "scenarios" / "comparison-sine.toml").read_text()
    text = text.replace('model = "../models/flight-sim-6-3.toml"', f"model = {json.dumps(str(ROOT / 'models' / 'flight-sim-6-3.toml'))}")
    text = text.replace("duration_s = 10.0", f"duration_s = {duration}")
    path = tmp_path / "sine.toml"
    path.write_text(text)
    return path


# wall-clock figures differ from run to run
VARYING = {"wall_time_s", "timing"}


def test_simulate_gives_the_summary_the_command_line_writes(cli, tmp_path):
    path = scenario(tmp_path)
    runs = hexapod.simulate(path)
    assert [r.label for r in runs][:2] == ["joint PD + gravity", "computed torque"]
    out = cli(["simulate", str(path), "--out", str(tmp_path / "out")])
    assert out.returncode == 0, out.stderr
    for r in runs:
        folder = r.label.lower()
        folder = "".join(c if c.isalnum() else "-" for c in folder)
        while "--" in folder:
            folder = folder.replace("--", "-")
        theirs = json.loads((tmp_path / "out" / folder.strip("-") / "summary.json").read_text())
        ours = {k: v for k, v in r.summary.items() if k not in VARYING}
        assert ours == {k: v for k, v in theirs.items() if k not in VARYING}, r.label
        assert r.stopped is None
        t = r.timeseries["time_s"]
        assert t.shape == (1000,) and t[1] - t[0] == pytest.approx(1e-3)
        assert r.timeseries["q_leg1_m"].shape == (1000,)


def test_overrides_are_set_and_checked(tmp_path):
    path = scenario(tmp_path)
    (run,) = [r for r in hexapod.simulate(path, duration_s=0.5, **{"plant.friction.scale": 1.3}) if r.label == "computed torque"]
    assert run.summary["duration_s"] == pytest.approx(0.5)
    with pytest.raises(hexapod.ScenarioFileError, match=r"key `plant.friction.scale` = -1"):
        hexapod.simulate(path, **{"plant.friction.scale": -1.0})
    with pytest.raises(hexapod.ScenarioFileError, match=r"unknown field `duraton_s`"):
        hexapod.simulate(path, duraton_s=1.0)


def test_to_pandas(tmp_path):
    pd = pytest.importorskip("pandas")
    run = hexapod.simulate(scenario(tmp_path, 0.2))[0]
    frame = run.to_pandas()
    assert isinstance(frame, pd.DataFrame) and len(frame) == 200 and "x_m" in frame
