"""Every failure path: fulcrum.Error with the CLI's message, ValueError for shapes."""
import subprocess

import numpy as np
import pytest

import fulcrum
from conftest import DATA, HUMANOID, PENDULUM, SOURCE_DIR


def test_error_is_a_runtime_error():
    assert issubclass(fulcrum.Error, RuntimeError)


def test_bad_urdf_path_names_the_file():
    with pytest.raises(fulcrum.Error, match="no_such_robot.urdf"):
        fulcrum.load_urdf("/nonexistent/no_such_robot.urdf")


def test_bad_urdf_content(tmp_path):
    bad = tmp_path / "broken.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'><parent link='a'/>"
                   "<child link='missing'/></joint></robot>")
    with pytest.raises(fulcrum.Error, match="broken.urdf"):
        fulcrum.load_urdf(str(bad))


def test_bad_scenario_path_names_the_file(tmp_path):
    with pytest.raises(fulcrum.Error, match="no_such_scenario.yaml"):
        fulcrum.Simulation(str(tmp_path / "no_such_scenario.yaml"))
    with pytest.raises(fulcrum.Error, match="no_such_scenario.yaml"):
        fulcrum.run_scenario(str(tmp_path / "no_such_scenario.yaml"), str(tmp_path / "out"))


def test_bad_scenario_message_is_the_clis(tmp_path, cli):
    bad = tmp_path / "bad_key.yaml"
    bad.write_text(f"robot:\n  urdf: {PENDULUM}\nphysics:\n  dtt: 0.001\n")
    with pytest.raises(fulcrum.Error) as e:
        fulcrum.Simulation(str(bad))
    msg = str(e.value)
    assert "bad_key.yaml" in msg and "physics.dtt" in msg and "\n" not in msg
    r = subprocess.run([cli, "run", str(bad), "--out", str(tmp_path / "o"), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 1
    assert r.stderr.strip() == "fulcrum: error: " + msg


@pytest.fixture(scope="module")
def model():
    return fulcrum.load_urdf(str(HUMANOID), floating=True)


def test_wrong_shapes_are_value_errors(model):
    m = model
    d = fulcrum.Data(m)
    q, v = m.neutral(), np.zeros(m.nv)
    with pytest.raises(ValueError, match=r"q must have shape \(nq,\) = \(33,\), got \(32,\)"):
        fulcrum.aba(m, d, q[:-1], v, v)
    with pytest.raises(ValueError, match=r"v must have shape \(nv,\) = \(32,\), got \(2, 16\)"):
        fulcrum.aba(m, d, q, v.reshape(2, 16), v)
    with pytest.raises(ValueError, match=r"tau must have shape \(nv,\) = \(32,\), got \(33,\)"):
        fulcrum.aba(m, d, q, v, np.zeros(33))
    with pytest.raises(ValueError, match=r"a must have shape \(nv,\)"):
        fulcrum.rnea(m, d, q, v, [])
    with pytest.raises(ValueError, match=r"q must have shape \(nq,\)"):
        fulcrum.crba(m, d, 1.0)
    with pytest.raises(ValueError, match="q must be convertible to a float64 array"):
        fulcrum.aba(m, d, ["a"] * m.nq, v, v)
    Q = np.tile(q, (4, 1))
    V = np.zeros((4, m.nv))
    with pytest.raises(ValueError, match=r"Q must have shape \(N, nq\) = \(N, 33\), got \(4, 32\)"):
        fulcrum.aba_batch(m, Q[:, :-1], V, V)
    with pytest.raises(ValueError, match=r"V must have shape \(4, nv\) = \(4, 32\), got \(3, 32\)"):
        fulcrum.aba_batch(m, Q, V[:3], V)
    with pytest.raises(ValueError, match=r"TAU must have shape \(4, nv\) = \(4, 32\), got \(32,\)"):
        fulcrum.aba_batch(m, Q, V, V[0])
    with pytest.raises(ValueError, match=r"threads = -1 is out of range \[0, 256\]"):
        fulcrum.aba_batch(m, Q, V, V, threads=-1)


def test_non_finite_inputs(model):
    m = model
    d = fulcrum.Data(m)
    q, v = m.neutral(), np.zeros(m.nv)
    bad = q.copy()
    bad[9] = np.nan
    with pytest.raises(fulcrum.Error, match=r"q\[9\] is not finite \(nan\)"):
        fulcrum.aba(m, d, bad, v, v)
    badv = v.copy()
    badv[31] = np.inf
    with pytest.raises(fulcrum.Error, match=r"v\[31\] is not finite \(inf\)"):
        fulcrum.rnea(m, d, q, badv, v)
    with pytest.raises(fulcrum.Error, match=r"v\[31\]"):
        fulcrum.centroidal(m, d, q, badv)
    Q = np.tile(q, (5, 1))
    V = np.zeros((5, m.nv))
    T = V.copy()
    T[3, 7] = -np.inf
    with pytest.raises(fulcrum.Error, match=r"TAU\[3, 7\] is not finite \(-inf\)"):
        fulcrum.aba_batch(m, Q, V, T, threads=2)


def test_data_of_another_model(model):
    other = fulcrum.load_urdf(str(HUMANOID), floating=True)  # same file, another Model
    d = fulcrum.Data(other)
    q, v = model.neutral(), np.zeros(model.nv)
    with pytest.raises(fulcrum.Error, match="aba: the Data was made for another Model"):
        fulcrum.aba(model, d, q, v, v)
    for fn, args in ((fulcrum.rnea, (q, v, v)), (fulcrum.crba, (q,)), (fulcrum.centroidal, (q, v))):
        with pytest.raises(fulcrum.Error, match="another Model"):
            fn(model, d, *args)
    with pytest.raises(TypeError):
        fulcrum.Data(None)


def test_unknown_joint(model):
    with pytest.raises(fulcrum.Error, match="unknown joint 'elbow_x'"):
        model.joint_q_index("elbow_x")
    with pytest.raises(fulcrum.Error, match="unknown joint 'elbow_x'"):
        model.joint_v_index("elbow_x")


def test_divergence_is_an_error():
    s = fulcrum.Simulation(str(DATA / "pendulum_diverge.yaml"))
    with pytest.raises(fulcrum.Error) as e:
        s.step(10)
    assert "\n" not in str(e.value) and str(e.value)
    assert s.step_count == 0  # left at the last good step
    # step2 reports it the same way.
    s.external_control = True
    s.step1()
    with pytest.raises(fulcrum.Error):
        s.step2()


def test_simulation_bad_inputs():
    s = fulcrum.Simulation(str(SOURCE_DIR / "scenarios" / "pendulum_free_fall_2dof.yaml"))
    with pytest.raises(fulcrum.Error, match="no actuator on joint 'knee' \\(actuators: hip\\)"):
        s.set_command("knee", 1.0)
    with pytest.raises(fulcrum.Error, match="actuator index 3 out of range \\(1 actuators\\)"):
        s.set_command(3, 1.0)
    with pytest.raises(fulcrum.Error, match="value is not finite"):
        s.set_command(0, float("nan"))
    with pytest.raises(TypeError):
        s.set_command(1.5, 1.0)
    with pytest.raises(ValueError, match=r"commands must have shape \(na,\) = \(1,\), got \(2,\)"):
        s.commands = [1.0, 2.0]
    with pytest.raises(ValueError, match="n must be >= 0"):
        s.step(-1)
    x = s.get_state()
    with pytest.raises(ValueError, match=rf"state must have shape \(state_size,\) = \({x.size},\), got \({x.size - 1},\)"):
        s.set_state(x[:-1])
    bad = x.copy()
    bad[3] = np.nan  # inside q
    h = s.state_hash
    with pytest.raises(fulcrum.Error, match="set_state"):
        s.set_state(bad)
    assert s.state_hash == h  # unchanged
    with pytest.raises(fulcrum.Error):
        fulcrum.Simulation(str(SOURCE_DIR / "scenarios" / "pendulum_free_fall_2dof.yaml"), duration=-1.0)
