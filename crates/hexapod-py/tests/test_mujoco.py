"""Every shipped model exported to MJCF and checked against MuJoCo: at random
states from hexapod's own kinematics, MuJoCo's dynamics solved with the loops
as hard constraints (its mass matrix, bias forces, the loop Jacobians and
their J̇·q̇, in a KKT system) give hexapod's forward dynamics; MuJoCo's own
soft-constraint answer is measured beside it; hexapod's static forces hold
MuJoCo's platform at home."""

import os

import numpy as np
import pytest

import hexapod
from conftest import MODELS, model_path, poses_near_home

if os.environ.get("HEXAPOD_REQUIRE_MUJOCO"):
    import mujoco
else:
    mujoco = pytest.importorskip("mujoco")


def export(cli, name, tmp_path):
    out = tmp_path / f"{name}.xml"
    run = cli(["export", "mjcf", model_path(name), "--out", str(out)])
    assert run.returncode == 0, run.stderr
    return mujoco.MjModel.from_xml_path(str(out))


def quat_matrix(q):
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.asarray(q, dtype=float))
    return m.reshape(3, 3)


def hinges(u, udot):
    """The universal joint's two angles (about x, then the turned y) and
    their rates that point a body's z along `u` (in its parent's frame)."""
    t2 = np.arcsin(u[0])
    t1 = np.arctan2(-u[1], u[2])
    d2 = udot[0] / np.cos(t2)
    d1 = (-udot[1] * u[2] + u[1] * udot[2]) / (u[1] ** 2 + u[2] ** 2)
    return (t1, t2), (d1, d2)


def set_state(m, d, hx, p, quat, v, w):
    """MuJoCo's qpos and qvel for the platform pose and twist (in {B})."""
    R = quat_matrix(quat)
    joints = hx.ik(p, quat)
    J = hx.jacobian(p, quat)
    qdot = J @ np.concatenate([v, w])
    d.qpos[:3], d.qpos[3:7] = p, quat
    d.qvel[:3], d.qvel[3:6] = v, R.T @ w  # MuJoCo: angular velocity in the body frame
    platform = m.body("platform").id
    for k in range(6):
        n = k + 1
        site = m.site(f"platform_joint{n}").id
        a_p = m.site_pos[site]
        x = p + R @ a_p
        xdot = v + np.cross(w, R @ a_p)
        qj = m.joint(f"leg{n}_q")
        u1, u2 = m.joint(f"leg{n}_u1"), m.joint(f"leg{n}_u2")
        d.qpos[qj.qposadr[0]] = joints[k]
        d.qvel[qj.dofadr[0]] = qdot[k]
        if hx.leg_kind == "ups":
            body = m.body(f"leg{n}_lower")
            Rb = quat_matrix(m.body_quat[body.id])
            L = x - m.body_pos[body.id]
            length = np.linalg.norm(L)
            u = L / length
            udot = (xdot - u * (u @ xdot)) / length
            frame = Rb
        else:
            slider = m.body(f"leg{n}_slider")
            Rs = quat_matrix(m.body_quat[slider.id])
            rail = Rs[:, 2]
            A = m.body_pos[slider.id] + rail * joints[k]
            link = x - A
            length = np.linalg.norm(link)
            u = link / length
            udot = (xdot - rail * qdot[k]) / length
            frame = Rs @ quat_matrix(m.body_quat[m.body(f"leg{n}_link").id])
        (t1, t2), (d1, d2) = hinges(frame.T @ u, frame.T @ udot)
        d.qpos[u1.qposadr[0]], d.qpos[u2.qposadr[0]] = t1, t2
        d.qvel[u1.dofadr[0]], d.qvel[u2.dofadr[0]] = d1, d2
    assert platform == m.jnt_bodyid[0]


def hard_constraint_acceleration(m, d):
    """qacc of M·qacc + c = τ + Jᵀλ with J·qacc + J̇·q̇ = 0 (the loops hard)."""
    nv = m.nv
    M = np.zeros((nv, nv))
    mujoco.mj_fullM(m, d, M)
    rows, bias = [], []
    for k in range(m.neq):
        s1, s2 = m.eq_obj1id[k], m.eq_obj2id[k]
        Jk = np.zeros((3, nv))
        Jdot = np.zeros((3, nv))
        for s, sign in ((s1, 1.0), (s2, -1.0)):
            jp = np.zeros((3, nv))
            mujoco.mj_jacSite(m, d, jp, None, s)
            jd = np.zeros((3, nv))
            mujoco.mj_jacDot(m, d, jd, None, d.site_xpos[s], m.site_bodyid[s])
            Jk += sign * jp
            Jdot += sign * jd
        rows.append(Jk)
        bias.append(Jdot @ d.qvel)
    J = np.vstack(rows)
    kkt = np.block([[M, J.T], [J, np.zeros((J.shape[0], J.shape[0]))]])
    rhs = np.concatenate([d.qfrc_actuator + d.qfrc_passive - d.qfrc_bias, -np.concatenate(bias)])
    return np.linalg.solve(kkt, rhs)[:nv]


def platform_acceleration(m, d, qacc):
    """The platform's [a; α] in {B} from MuJoCo's qacc (α is in the body frame there)."""
    R = quat_matrix(d.qpos[3:7])
    return np.concatenate([qacc[:3], R @ qacc[3:6]])


@pytest.mark.parametrize("name", MODELS)
def test_hard_constraint_dynamics_are_hexapods(cli, name, tmp_path):
    m = export(cli, name, tmp_path)
    # hexapod's plant without friction: MuJoCo's damping off as well
    m.dof_damping[:] = 0.0
    d = mujoco.MjData(m)
    hx = hexapod.Model.load(model_path(name))
    n = 20
    position, quaternion = poses_near_home(hx, n, seed=11)
    rng = np.random.default_rng(12)
    v, w = rng.normal(0, 0.1, (n, 3)), rng.normal(0, 0.2, (n, 3))
    static = hx.inverse_dynamics(position, quaternion, np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)))
    forces = static + rng.normal(0, 50.0, (n, 6))
    ours_lin, ours_ang = hx.forward_dynamics(position, quaternion, v, w, forces, friction=False)
    worst_hard, worst_soft, worst_closure = 0.0, 0.0, 0.0
    for i in range(n):
        set_state(m, d, hx, position[i], quaternion[i], v[i], w[i])
        d.ctrl[:] = forces[i]
        mujoco.mj_forward(m, d)
        # the state closes every loop: position and velocity residuals
        closure = max(np.max(np.abs(d.efc_pos)), np.max(np.abs(d.efc_vel)))
        worst_closure = max(worst_closure, closure)
        ours = np.concatenate([ours_lin[i], ours_ang[i]])
        scale = max(1.0, np.max(np.abs(ours)))
        hard = platform_acceleration(m, d, hard_constraint_acceleration(m, d))
        soft = platform_acceleration(m, d, d.qacc)
        worst_hard = max(worst_hard, np.max(np.abs(hard - ours)) / scale)
        worst_soft = max(worst_soft, np.max(np.abs(soft - ours)) / scale)
    print(f"\n{name}: loop closure {worst_closure:.1e}, hard-constraint relative error {worst_hard:.1e}, "
          f"MuJoCo's soft solution {worst_soft:.1e}")
    assert worst_closure < 1e-12
    assert worst_hard < 1e-9
    # MuJoCo's own (soft) answer: about 1 − impedance, relative
    assert worst_soft < 1e-2


@pytest.mark.parametrize("name", MODELS)
def test_static_forces_hold_the_platform_at_home(cli, name, tmp_path):
    m = export(cli, name, tmp_path)
    d = mujoco.MjData(m)
    hx = hexapod.Model.load(model_path(name))
    mujoco.mj_resetDataKeyframe(m, d, m.key("home").id)
    p, q = hx.home
    zero = np.zeros(3)
    d.ctrl[:] = hx.inverse_dynamics(p, q, zero, zero, zero, zero)
    mujoco.mj_forward(m, d)
    hard = platform_acceleration(m, d, hard_constraint_acceleration(m, d))
    soft = platform_acceleration(m, d, d.qacc)
    print(f"\n{name} at home: hard {np.max(np.abs(hard)):.1e}, soft {np.max(np.abs(soft)):.1e} (m/s², rad/s²)")
    assert np.max(np.abs(hard)) < 1e-9 * 9.81
    assert np.max(np.abs(soft)) < 5e-3
