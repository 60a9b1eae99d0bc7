"""Shared fixtures: the repository's models, the `hexapod` binary to compare with."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]
MODELS = ["flight-sim-6-3", "hexaslide", "hexaglide"]


@pytest.fixture(scope="session")
def cli():
    """The command line's `hexapod`, built when it is missing."""
    given = os.environ.get("HEXAPOD_BIN")
    path = Path(given) if given else ROOT / "target" / "release" / "hexapod"
    if not path.exists():
        cargo = shutil.which("cargo")
        assert cargo, "no hexapod binary and no cargo to build one"
        subprocess.run([cargo, "build", "--release", "-p", "hexapod-cli"], cwd=ROOT, check=True)
    assert path.exists(), path

    def run(args, lines=None):
        text = "".join(json.dumps(line) + "\n" for line in (lines or []))
        out = subprocess.run([str(path), *args], input=text, capture_output=True, text=True)
        return out

    return run


def model_path(name):
    return str(ROOT / "models" / f"{name}.toml")


def poses_near_home(model, n, seed, reach=0.02, tilt=0.04):
    """`n` poses within `reach` metres and `tilt` radians of home."""
    rng = np.random.default_rng(seed)
    p0, q0 = model.home
    position = p0 + rng.uniform(-reach, reach, size=(n, 3))
    angles = rng.uniform(-tilt, tilt, size=(n, 3))
    # small rotations about {B}'s axes, composed with home's (identity here)
    half = np.linalg.norm(angles, axis=1) / 2
    axis = angles / np.maximum(np.linalg.norm(angles, axis=1, keepdims=True), 1e-300)
    quaternion = np.column_stack([np.cos(half), axis * np.sin(half)[:, None]])
    assert np.allclose(q0, [1, 0, 0, 0])
    return position, quaternion
