"""Every call against the command line's answer on the same inputs, and
against what the mechanics says (finite differences, Jᵀ·F = Y·p)."""

import numpy as np
import pytest

import hexapod
from conftest import MODELS, model_path, poses_near_home


@pytest.mark.parametrize("name", MODELS)
def test_ik_and_fk_agree_with_the_command_line(cli, name):
    m = hexapod.Model.load(model_path(name))
    position, quaternion = poses_near_home(m, 40, seed=1)
    joints = m.ik(position, quaternion)
    assert joints.shape == (40, 6) and joints.dtype == np.float64
    out = cli(["ik", model_path(name)], [{"position": list(p), "quaternion": list(q)} for p, q in zip(position, quaternion)])
    assert out.returncode == 0, out.stderr
    theirs = np.array([__import__("json").loads(line)["joints"] for line in out.stdout.splitlines()])
    assert np.max(np.abs(joints - theirs)) <= 1e-15

    p, q = m.fk(joints)
    out = cli(["fk", "--cold", model_path(name)], [{"joints": list(j)} for j in joints])
    assert out.returncode == 0, out.stderr
    rows = [__import__("json").loads(line) for line in out.stdout.splitlines()]
    assert np.max(np.abs(p - np.array([r["position"] for r in rows]))) <= 1e-15
    assert np.max(np.abs(q - np.array([r["quaternion"] for r in rows]))) <= 1e-15
    # and FK∘IK is the identity, to the solver's tolerance
    assert np.max(np.abs(p - position)) < 1e-9
    assert np.max(np.abs(np.abs(np.sum(q * quaternion, axis=1)) - 1)) < 1e-12


@pytest.mark.parametrize("name", MODELS)
@pytest.mark.parametrize("friction", [True, False])
def test_dynamics_agree_with_the_command_line(cli, name, friction):
    import json

    m = hexapod.Model.load(model_path(name))
    position, quaternion = poses_near_home(m, 20, seed=2)
    rng = np.random.default_rng(3)
    v, w = rng.normal(0, 0.1, (20, 3)), rng.normal(0, 0.2, (20, 3))
    a, al = rng.normal(0, 1.0, (20, 3)), rng.normal(0, 2.0, (20, 3))
    forces = m.inverse_dynamics(position, quaternion, v, w, a, al, friction=friction)
    flag = [] if friction else ["--no-friction"]
    lines = [
        {"position": list(p), "quaternion": list(q), "velocity": list(vv), "angular_velocity": list(ww),
         "linear_acceleration": list(aa), "angular_acceleration": list(bb)}
        for p, q, vv, ww, aa, bb in zip(position, quaternion, v, w, a, al)
    ]
    out = cli(["dynamics", "inverse", model_path(name), *flag], lines)
    assert out.returncode == 0, out.stderr
    theirs = np.array([json.loads(line)["forces"] for line in out.stdout.splitlines()])
    assert np.max(np.abs(forces - theirs)) <= 1e-15 * max(1.0, np.max(np.abs(theirs)))

    lin, ang = m.forward_dynamics(position, quaternion, v, w, forces, friction=friction)
    lines = [
        {"position": list(p), "quaternion": list(q), "velocity": list(vv), "angular_velocity": list(ww), "forces": list(f)}
        for p, q, vv, ww, f in zip(position, quaternion, v, w, forces)
    ]
    out = cli(["dynamics", "forward", model_path(name), *flag], lines)
    assert out.returncode == 0, out.stderr
    rows = [json.loads(line) for line in out.stdout.splitlines()]
    assert np.max(np.abs(lin - np.array([r["linear_acceleration"] for r in rows]))) <= 1e-15 * 10
    assert np.max(np.abs(ang - np.array([r["angular_acceleration"] for r in rows]))) <= 1e-15 * 10
    # forward undoes inverse
    assert np.max(np.abs(lin - a)) < 1e-9 and np.max(np.abs(ang - al)) < 1e-9


@pytest.mark.parametrize("name", MODELS)
def test_jacobian_is_the_derivative_of_ik(name):
    m = hexapod.Model.load(model_path(name))
    position, quaternion = poses_near_home(m, 10, seed=4)
    J = m.jacobian(position, quaternion)
    assert J.shape == (10, 6, 6)
    rng = np.random.default_rng(5)
    twist = rng.normal(size=(10, 6))
    h = 1e-6

    def moved(s):
        p = position + s * h * twist[:, :3]
        w = s * h * twist[:, 3:]
        angle = np.linalg.norm(w, axis=1)
        dq = np.column_stack([np.cos(angle / 2), w / np.maximum(angle, 1e-300)[:, None] * np.sin(angle / 2)[:, None]])
        # rotate about {B}'s axes: dq ⊗ q
        w0, x0, y0, z0 = dq.T
        w1, x1, y1, z1 = quaternion.T
        q = np.column_stack([
            w0 * w1 - x0 * x1 - y0 * y1 - z0 * z1,
            w0 * x1 + x0 * w1 + y0 * z1 - z0 * y1,
            w0 * y1 - x0 * z1 + y0 * w1 + z0 * x1,
            w0 * z1 + x0 * y1 - y0 * x1 + z0 * w1,
        ])
        return m.ik(p, q)

    numeric = (moved(1) - moved(-1)) / (2 * h)
    analytic = np.einsum("nij,nj->ni", J, twist)
    assert np.max(np.abs(numeric - analytic)) < 1e-7


@pytest.mark.parametrize("name", MODELS)
def test_regressor_times_parameters_is_the_generalized_force(name):
    m = hexapod.Model.load(model_path(name))
    position, quaternion = poses_near_home(m, 10, seed=6)
    rng = np.random.default_rng(7)
    v, w = rng.normal(0, 0.1, (10, 3)), rng.normal(0, 0.2, (10, 3))
    a, al = rng.normal(0, 1.0, (10, 3)), rng.normal(0, 2.0, (10, 3))
    Y = m.regressor(position, quaternion, v, w, a, al)
    assert Y.shape == (10, 6, len(m.parameter_names)) == (10, 6, m.parameters.size)
    forces = m.inverse_dynamics(position, quaternion, v, w, a, al)
    J = m.jacobian(position, quaternion)
    generalized = np.einsum("nji,nj->ni", J, forces)  # Jᵀ·F
    assert np.max(np.abs(Y @ m.parameters - generalized)) < 1e-9 * np.max(np.abs(generalized))


def test_model_facts():
    m = hexapod.Model.load(model_path("flight-sim-6-3"))
    assert m.leg_kind == "ups" and m.name == "flight-sim-6-3"
    assert m.platform_mass_kg == 45.2
    np.testing.assert_array_equal(m.platform_com_m, [0.0, 0.0, 0.25])
    assert m.joint_ranges.shape == (6, 2) and np.all(m.joint_ranges == [0.95, 1.6])
    np.testing.assert_allclose(m.home_joints, 1.2604185, atol=1e-6)
    assert hexapod.Model.load(model_path("hexaslide")).leg_kind == "pus"
    text = open(model_path("flight-sim-6-3")).read()
    same = hexapod.Model.from_toml(text, model_path("flight-sim-6-3"))
    np.testing.assert_array_equal(same.home_joints, m.home_joints)


def test_single_rows_give_single_results():
    m = hexapod.Model.load(model_path("flight-sim-6-3"))
    p, q = m.home
    j = m.ik(p, q)
    assert j.shape == (6,)
    pos, quat = m.fk(j)
    assert pos.shape == (3,) and quat.shape == (4,)
    assert m.jacobian(p, q).shape == (6, 6)
    # lists are taken as arrays
    assert np.array_equal(m.ik(list(p), list(q)), j)


def test_large_batches_run_in_parallel_and_match_small_ones():
    m = hexapod.Model.load(model_path("hexaglide"))
    position, quaternion = poses_near_home(m, 20_000, seed=8)
    big = m.ik(position, quaternion)
    small = np.vstack([m.ik(position[k:k + 1000], quaternion[k:k + 1000]) for k in range(0, 20_000, 1000)])
    assert np.array_equal(big, small)
