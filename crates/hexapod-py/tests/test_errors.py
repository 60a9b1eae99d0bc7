"""Bad shapes and dtypes are refused by argument; a bad row raises its typed
exception naming the row, or with errors="nan" is NaN and masked."""

import numpy as np
import pytest

import hexapod
from conftest import model_path, poses_near_home


@pytest.fixture(scope="module")
def m():
    return hexapod.Model.load(model_path("flight-sim-6-3"))


def test_shapes_and_dtypes_name_the_argument(m):
    p, q = m.home
    with pytest.raises(ValueError, match=r"position: expected shape \(N, 3\) or \(3,\), got \(5, 4\)"):
        m.ik(np.zeros((5, 4)), np.zeros((5, 4)))
    with pytest.raises(ValueError, match=r"quaternion has 2 rows, position 3"):
        m.ik(np.tile(p, (3, 1)), np.tile(q, (2, 1)))
    with pytest.raises(TypeError, match=r"joints: expected an array of float64, got dtype int64"):
        m.fk(np.ones((2, 6), dtype=np.int64))
    with pytest.raises(TypeError, match=r"position: expected an array of float64"):
        m.ik("home", q)
    with pytest.raises(ValueError, match=r'errors="maybe": expected "raise"'):
        m.ik(p, q, errors="maybe")


def test_a_bad_row_raises_its_typed_error_with_its_row(m):
    position, quaternion = poses_near_home(m, 6, seed=1)
    position[2, 1] = np.nan
    with pytest.raises(hexapod.InputError, match=r"row 2: position\[1\] is NaN") as e:
        m.ik(position, quaternion)
    assert e.value.row == 2
    assert isinstance(e.value, ValueError) and isinstance(e.value, hexapod.HexapodError)

    # a leg that changes length reaches any pose; a slider's link does not
    slides = hexapod.Model.load(model_path("hexaslide"))
    far, quaternion = poses_near_home(slides, 6, seed=1)
    far[4] += [0.0, 0.0, 10.0]  # ten metres up: no link reaches
    with pytest.raises(hexapod.UnreachableError, match=r"row 4: leg \d") as e:
        slides.ik(far, quaternion)
    assert e.value.row == 4

    quaternion[1] = [1.0, 0.1, 0.0, 0.0]
    with pytest.raises(hexapod.InputError, match=r"row 1: quaternion has norm 1.0049"):
        m.ik(position, quaternion)


def test_errors_nan_gives_nan_rows_and_a_mask(m):
    slides = hexapod.Model.load(model_path("hexaslide"))
    position, quaternion = poses_near_home(slides, 6, seed=1)
    position[4] += [0.0, 0.0, 10.0]
    joints, ok = slides.ik(position, quaternion, errors="nan")
    assert ok.dtype == bool and list(ok) == [True, True, True, True, False, True]
    assert np.all(np.isnan(joints[4])) and np.all(np.isfinite(joints[ok]))
    np.testing.assert_array_equal(joints[ok], slides.ik(position[ok], quaternion[ok]))
    p, q, ok = m.fk(np.vstack([m.home_joints, [2.0] * 6]), errors="nan")
    assert list(ok) == [True, False] and np.all(np.isnan(p[1])) and np.all(np.isnan(q[1]))


def test_fk_and_dynamics_failures_are_typed(m):
    with pytest.raises(hexapod.InputError, match=r"row 0: leg 1 joint at 2 m is outside its range"):
        m.fk([2.0] * 6)
    # a joint set that no pose fits: Newton from home cannot converge
    with pytest.raises((hexapod.NotConvergedError, hexapod.UnreachableError), match=r"row 0"):
        m.fk([0.95, 1.6, 0.95, 1.6, 0.95, 1.6], max_iterations=3)
    p, q = m.home
    with pytest.raises(hexapod.InputError, match=r"row 0: leg \d joint at .* outside its range"):
        m.inverse_dynamics(p + [0, 0, 0.5], q, [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0])
    with pytest.raises(hexapod.OverflowError, match=r"row 0: .*not finite"):
        m.inverse_dynamics(p, q, [0, 0, 0], [0, 0, 0], [1e308, 1e308, 0], [0, 0, 0])


def test_bad_model_files_name_the_file_and_key(tmp_path):
    with pytest.raises(hexapod.ModelFileError, match=r"nope.toml"):
        hexapod.Model.load(tmp_path / "nope.toml")
    text = open(model_path("flight-sim-6-3")).read().replace("mass_kg = 45.2", "mass_kg = -45.2")
    with pytest.raises(hexapod.ModelFileError, match=r"platform.mass_kg"):
        hexapod.Model.from_toml(text, "bad.toml")
