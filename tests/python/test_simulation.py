"""Scenarios stepped from Python: the CLI's state hash, a Python controller
through step1/step2, sensors, and branching with get_state/set_state."""
import json
import math
import subprocess

import numpy as np
import pytest

import fulcrum
from conftest import DATA, SOURCE_DIR

FREE_FALL = SOURCE_DIR / "scenarios" / "pendulum_free_fall_2dof.yaml"
KICK = SOURCE_DIR / "scenarios" / "humanoid_kick.yaml"
TORQUE = DATA / "pendulum_torque.yaml"


def cli_summary(cli, scenario, out, duration=None):
    cmd = [cli, "run", str(scenario), "--out", str(out), "--quiet"]
    if duration is not None:
        cmd += ["--duration", repr(duration)]
    subprocess.run(cmd, check=True)
    with open(out / "summary.json") as f:
        return json.load(f)


def test_free_fall_matches_cli(cli, tmp_path):
    s = fulcrum.Simulation(str(FREE_FALL))
    assert s.planned_steps == round(0.8 / 0.00025)
    assert s.step_count == 0 and s.time == 0.0
    h0 = s.state_hash
    s.step(1000)
    assert s.step_count == 1000
    assert s.state_hash != h0
    s.step(s.planned_steps - 1000)
    assert s.step_count == s.planned_steps
    assert s.time == pytest.approx(0.8, abs=1e-12)
    summary = cli_summary(cli, FREE_FALL, tmp_path / "cli")
    assert summary["state_hash"] == s.state_hash
    assert summary["steps"] == s.planned_steps
    # The pendulum falls (that is the experiment): the hip leaves 0.1 rad far behind.
    assert abs(s.q[s.model.joint_q_index("hip")]) > 0.5


def test_humanoid_kick_short_matches_cli(cli, tmp_path):
    s = fulcrum.Simulation(str(KICK), duration=0.25)
    assert s.planned_steps == round(0.25 / s.dt)
    s.step(s.planned_steps)
    summary = cli_summary(cli, KICK, tmp_path / "cli", duration=0.25)
    assert summary["state_hash"] == s.state_hash
    # run_scenario gives the same summary as the CLI (but the wall time).
    py = fulcrum.run_scenario(str(KICK), str(tmp_path / "py"), duration=0.25)
    assert py["state_hash"] == summary["state_hash"]
    for k in summary:
        if "wall" not in k and k not in ("files", "out_dir", "outputs"):
            assert py[k] == summary[k], k
    assert (tmp_path / "py" / "run.flog").exists()


def run_pd(s, kp, kd, steps):
    """A PD on every actuated joint from the encoders, at the control rate."""
    s.external_control = True
    idx = [s.model.joint_names.index(n) for n in s.actuator_names]
    updates = 0
    for _ in range(steps):
        s.step1()
        if s.control_due:
            sens = s.sensors
            assert sens["t"] == pytest.approx(s.time, abs=1e-15)
            for a, j in enumerate(idx):
                s.set_command(a, -kp * sens["q"][j] - kd * sens["v"][j])
            updates += 1
        s.step2()
    return updates


def com_height(s):
    m = s.model
    com, _, _ = fulcrum.centroidal(m, fulcrum.Data(m), s.q, s.v)
    return com[2]


def test_python_pd_holds_the_pendulum():
    s = fulcrum.Simulation(str(TORQUE))
    assert s.actuator_names == ["hip"]
    assert s.actuator_modes == ["torque"]
    hip_q = s.model.joint_q_index("hip")
    z0 = s.q[2]
    com0 = com_height(s)
    assert com0 == pytest.approx(0.29, abs=0.01)  # docs in robots/models/paper_pendulum.urdf
    steps = s.planned_steps  # 2 s
    updates = run_pd(s, kp=80.0, kd=8.0, steps=steps)
    assert updates == steps // s.control_every
    assert s.step_count == steps
    # Held upright: the hip at 0 (from 0.05 rad), at rest, the foot flat on the ground.
    assert abs(s.q[hip_q]) < 1e-3
    assert abs(s.v[s.model.joint_v_index("hip")]) < 5e-3
    assert abs(s.q[2] - z0) < 1e-3
    quat = s.q[3:7]
    assert 2 * math.acos(min(1.0, abs(quat[0]))) < 2e-3  # the foot turned less than 2 mrad
    # The sole carries the weight (13.5 kg), the F/T sensor and the contact agree.
    sens = s.sensors
    weight = 13.5 * 9.81
    assert sens["ft"][0]["normal_force"] == pytest.approx(weight, rel=0.02)
    assert s.sole_wrenches[0]["normal_force"] == pytest.approx(weight, rel=0.02)
    assert s.sole_wrenches[0]["status"] == "touching"
    # The IMU was read at the last controller update (at most control_every steps ago).
    assert list(sens["imu_quaternion"]) == pytest.approx(list(quat), abs=1e-6)
    # The centre of gravity stays over the sole, at its initial height.
    assert com_height(s) == pytest.approx(com0, abs=2e-3)
    # The held command is the PD's last output.
    assert s.commands.shape == (1,)
    assert abs(s.commands[0]) < 60.0


def test_without_control_the_pendulum_falls():
    s = fulcrum.Simulation(str(TORQUE))
    s.external_control = True
    s.set_command("hip", 0.0)
    com0 = com_height(s)
    s.step(s.planned_steps)
    assert com_height(s) < 0.5 * com0  # fell


def test_external_control_and_step_agree():
    """step() with the controller detached == step1 + step2 with the same held commands."""
    a = fulcrum.Simulation(str(TORQUE))
    b = fulcrum.Simulation(str(TORQUE))
    for s in (a, b):
        s.external_control = True
        s.set_command("hip", 1.5)
    a.step(400)
    for _ in range(400):
        b.step1()
        b.step2()
    assert a.state_hash == b.state_hash
    assert np.array_equal(a.q, b.q)


def test_commands_property():
    s = fulcrum.Simulation(str(TORQUE))
    s.external_control = True
    s.commands = [2.5]
    assert list(s.commands) == [2.5]
    s.set_command(0, -1.0, rate=0.0)
    assert list(s.commands) == [-1.0]
    assert s.external_control


def test_get_set_state_branching():
    s = fulcrum.Simulation(str(FREE_FALL))
    s.step(500)
    x = s.get_state()
    assert x.shape == (s.state_size,)
    assert x[0] == 500  # the step count leads the flat state
    s.step(100)
    h1, q1 = s.state_hash, s.q
    s.set_state(x)
    assert s.step_count == 500
    s.step(100)
    assert s.state_hash == h1
    assert np.array_equal(s.q, q1)
    # A second simulation restored from the array continues identically.
    t = fulcrum.Simulation(str(FREE_FALL))
    t.set_state(x)
    t.step(100)
    assert t.state_hash == h1


def test_sensors_layout():
    s = fulcrum.Simulation(str(FREE_FALL))
    s.step(8)
    sens = s.sensors
    assert set(sens) >= {"t", "q", "v", "imu_quaternion", "gyro", "ft"}
    assert sens["q"].shape == (1,) and sens["v"].shape == (1,)
    assert sens["imu_quaternion"].shape == (4,) and sens["gyro"].shape == (3,)
    assert len(sens["ft"]) == 1
    ft = sens["ft"][0]
    assert ft["wrench"].shape == (6,) and ft["zmp_sole"].shape == (3,) and ft["zmp_world"].shape == (3,)
    assert ft["normal_force"] == pytest.approx(13.5 * 9.81, rel=0.05)
    assert sens["q"][0] == pytest.approx(0.1, abs=0.01)  # the encoder at the start of the fall
    assert s.sole_names == ["sole"]


def test_reattaching_the_scenarios_controller():
    a = fulcrum.Simulation(str(FREE_FALL))
    b = fulcrum.Simulation(str(FREE_FALL))
    b.external_control = True
    b.external_control = False
    a.step(400)
    b.step(400)
    assert a.state_hash == b.state_hash
    # Detached, the controller's servo command stays what it was: another run.
    c = fulcrum.Simulation(str(FREE_FALL))
    c.external_control = True
    c.set_command("hip", 3.0)  # velocity mode: w_d = 3 rad/s
    c.step(400)
    assert c.state_hash != a.state_hash
    assert c.v[c.model.joint_v_index("hip")] > a.v[a.model.joint_v_index("hip")]


def test_step_split_applies_the_scenarios_pushes(tmp_path):
    """step1/step2 apply the scenario's pushes as step() does: the push-recovery
    scenario stepped both ways (controller detached in both) through its push at
    t = 1 s gives the same bits, and differs from the same scenario without
    the push (so the push was applied)."""
    push = SOURCE_DIR / "scenarios" / "humanoid_push_one_leg.yaml"
    text = push.read_text()
    assert "pushes:" in text and "../robots/models/humanoid26.urdf" in text
    urdf = str(SOURCE_DIR / "robots" / "models" / "humanoid26.urdf")
    nopush = tmp_path / "no_push.yaml"
    nopush.write_text(text.replace("../robots/models/humanoid26.urdf", urdf).split("pushes:")[0]
                      + "outputs:\n  sticks_every: 0.25\n")
    sims = [fulcrum.Simulation(str(p), duration=1.05) for p in (push, push, nopush)]
    for s in sims:
        s.external_control = True
    a, b, c = sims
    a.step(a.planned_steps)
    for _ in range(b.planned_steps):
        b.step1()
        b.step2()
    c.step(c.planned_steps)
    assert a.planned_steps == b.planned_steps == c.planned_steps == round(1.05 / a.dt)
    assert b.state_hash == a.state_hash
    assert np.array_equal(a.q, b.q)
    assert c.state_hash != a.state_hash
    # The 60 N, 10 ms push on the 8 kg robot: about 0.075 m/s of base velocity in x.
    assert abs((a.v - c.v)[3]) > 0.02, (a.v - c.v)[:6]


PUSH = SOURCE_DIR / "scenarios" / "humanoid_push_one_leg.yaml"
C_DIVERGE = SOURCE_DIR / "tests" / "data" / "c" / "diverge.yaml"


def _hash_after(s, x, steps):
    s.set_state(x)
    s.step(steps)
    return s.state_hash


def test_set_state_drops_the_pending_push():
    # 2 steps into the push (t = 1 s), step1 applies it, set_state(x): the push
    # must not be applied twice (the future depends only on x).
    a = fulcrum.Simulation(str(PUSH))
    a.step(4002)
    x = a.get_state()
    a.step1()
    h_split = _hash_after(a, x, 200)
    b = fulcrum.Simulation(str(PUSH))
    b.step(4002)
    assert _hash_after(b, x, 200) == h_split


def test_a_diverged_step_changes_nothing_and_does_not_linger():
    a = fulcrum.Simulation(str(C_DIVERGE))
    a.step(30)  # the 1e8 N push starts at step 40
    x = a.get_state()
    before = None
    with pytest.raises(fulcrum.Error):
        while True:
            before, h0 = a.get_state(), a.state_hash
            a.step(1)
    after = a.get_state()
    assert np.array_equal(after.view(np.uint64), before.view(np.uint64))  # every entry, bit for bit
    assert a.state_hash == h0
    h = _hash_after(a, x, 5)
    b = fulcrum.Simulation(str(C_DIVERGE))
    b.step(30)
    assert _hash_after(b, x, 5) == h


def test_model_gravity_is_settable():
    m = fulcrum.load_urdf(str(SOURCE_DIR / "robots" / "models" / "paper_pendulum.urdf"), floating=False)
    np.testing.assert_array_equal(m.gravity, [0.0, 0.0, -9.81])
    d = fulcrum.Data(m)
    q = m.neutral()
    q[0] = 0.3
    z = np.zeros(m.nv)
    a_earth = fulcrum.aba(m, d, q, z, z)
    m.gravity = [0.0, 0.0, -1.62]
    np.testing.assert_array_equal(m.gravity, [0.0, 0.0, -1.62])
    a_moon = fulcrum.aba(m, d, q, z, z)
    # With no velocity and no torque the acceleration is linear in g.
    np.testing.assert_allclose(a_moon, a_earth * (1.62 / 9.81), rtol=1e-12, atol=1e-15)
    with pytest.raises(fulcrum.Error, match=r"gravity\[2\] is not finite"):
        m.gravity = [0.0, 0.0, float("nan")]
    with pytest.raises(fulcrum.Error, match="expected 3 numbers"):
        m.gravity = [0.0, -9.81]
    np.testing.assert_array_equal(m.gravity, [0.0, 0.0, -1.62])


def test_a_simulations_model_refuses_gravity():
    # s.model is the world's own model: a write would change the simulation
    # behind its lock (the C API refuses it as well), so it is refused, and
    # stays refused after the Simulation object is gone.
    s = fulcrum.Simulation(str(KICK))
    m = s.model
    with pytest.raises(fulcrum.Error, match="read-only"):
        m.gravity = [0.0, 0.0, -1.62]
    np.testing.assert_array_equal(m.gravity, [0.0, 0.0, -9.81])
    s.step(40)
    fresh = fulcrum.Simulation(str(KICK))
    fresh.step(40)
    assert s.state_hash == fresh.state_hash  # the refused write changed nothing
    del s
    with pytest.raises(fulcrum.Error, match="read-only"):
        m.gravity = [0.0, 0.0, -1.62]


def test_collision_geometry_contacts():
    """robot.collisions: the ball dropped from 10 cm rests on its sphere at the
    static sink m g / k (tests/data/collision/ball_drop.yaml), as the C API reports it."""
    s = fulcrum.Simulation(str(SOURCE_DIR / "tests" / "data" / "collision" / "ball_drop.yaml"))
    assert s.contacts == []  # in the air
    s.step(s.planned_steps)
    c = s.contacts
    assert len(c) == 1
    assert c[0]["geometry"] == "ball/collision[0]" and c[0]["link"] == "ball" and c[0]["slot"] == 0
    assert c[0]["status"] == "touching"
    assert c[0]["depth"] == pytest.approx(9.81 / 1.0e5, rel=1e-6)
    assert c[0]["force"][2] == pytest.approx(9.81, rel=1e-7)
    assert c[0]["point"][2] == pytest.approx(0.0, abs=1e-15)
    assert list(c[0]["normal"]) == [0.0, 0.0, 1.0]
