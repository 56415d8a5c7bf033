"""Python and the C API give the same answer on the same input: the model of a
simulation, the contact status names, the validation of q, and the thread
counts. The C side is reached through ctypes on libfulcrum_c (FULCRUM_C_LIBRARY,
set by bindings/python/CMakeLists.txt)."""
import ctypes
import gc
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import fulcrum
from conftest import HUMANOID, SOURCE_DIR, random_state

KICK = SOURCE_DIR / "scenarios" / "humanoid_kick.yaml"
SLAB = SOURCE_DIR / "tests" / "data" / "bindings" / "slab_incline.yaml"
GRID = SOURCE_DIR / "tests" / "data" / "sweeps" / "pendulum_grid.yaml"
STATUS_NAMES = ["lifted", "touching", "sliding", "partial"]  # FULCRUM_CONTACT_* 0..3


@pytest.fixture(scope="module")
def capi():
    path = os.environ.get("FULCRUM_C_LIBRARY")
    assert path and os.path.exists(path), "FULCRUM_C_LIBRARY must name libfulcrum_c (ctest sets it)"
    lib = ctypes.CDLL(path)
    P, D, I = ctypes.c_void_p, ctypes.POINTER(ctypes.c_double), ctypes.c_int
    lib.fulcrum_last_error.restype = ctypes.c_char_p
    lib.fulcrum_contact_status_name.restype = ctypes.c_char_p
    lib.fulcrum_contact_status_name.argtypes = [I]
    lib.fulcrum_model_load_urdf.restype = P
    lib.fulcrum_model_load_urdf.argtypes = [ctypes.c_char_p, I, ctypes.c_char_p, ctypes.c_size_t]
    lib.fulcrum_model_free.argtypes = [P]
    lib.fulcrum_data_new.restype = P
    lib.fulcrum_data_new.argtypes = [P]
    lib.fulcrum_data_free.argtypes = [P]
    lib.fulcrum_aba.argtypes = [P, P, D, D, D, D]
    lib.fulcrum_sim_load.restype = P
    lib.fulcrum_sim_load.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_size_t]
    lib.fulcrum_sim_free.argtypes = [P]
    lib.fulcrum_sim_model.restype = P
    lib.fulcrum_sim_model.argtypes = [P]
    lib.fulcrum_sim_step.argtypes = [P, ctypes.c_long]
    lib.fulcrum_sim_sole_wrench.argtypes = [P, I, D, D, D, ctypes.POINTER(I), ctypes.POINTER(I)]
    return lib


def ptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def c_aba(lib, model_handle, q, v, tau):
    """(status, qdd, message) of fulcrum_aba."""
    d = lib.fulcrum_data_new(model_handle)
    out = np.zeros(len(v))
    q, v, tau = (np.ascontiguousarray(x, dtype=float) for x in (q, v, tau))
    r = lib.fulcrum_aba(model_handle, d, ptr(q), ptr(v), ptr(tau), ptr(out))
    msg = lib.fulcrum_last_error().decode()
    lib.fulcrum_data_free(d)
    return r, out, msg


# ---- the model of a simulation ------------------------------------------------

def test_simulation_model_is_one_object_that_pairs_with_its_data():
    s = fulcrum.Simulation(str(KICK))
    assert s.model is s.model
    d = fulcrum.Data(s.model)
    tau = np.zeros(s.model.nv)
    a = fulcrum.aba(s.model, d, s.q, s.v, tau)  # refused before: "the Data was made for another Model"
    assert a.shape == (s.model.nv,) and np.all(np.isfinite(a))
    assert fulcrum.aba(s.model, fulcrum.Data(s.model), s.q, s.v, tau).tobytes() == a.tobytes()


def test_simulation_model_agrees_with_the_c_api_and_outlives_the_simulation(capi):
    s = fulcrum.Simulation(str(KICK))
    s.step(20)
    q, v = s.q, s.v
    tau = np.linspace(-1.0, 1.0, s.model.nv)
    tau[:6] = 0.0
    a_py = fulcrum.aba(s.model, fulcrum.Data(s.model), q, v, tau)
    cs = capi.fulcrum_sim_load(str(KICK).encode(), None, 0)
    assert cs
    try:
        assert capi.fulcrum_sim_step(cs, 20) == 0
        r, a_c, msg = c_aba(capi, capi.fulcrum_sim_model(cs), q, v, tau)
        assert r == 0, msg
    finally:
        capi.fulcrum_sim_free(cs)
    assert a_py.tobytes() == a_c.tobytes()  # the same model, armatures included, bit for bit
    m = s.model
    del s
    gc.collect()
    assert m.nv == len(tau)  # the model keeps the world that owns it alive
    assert fulcrum.aba(m, fulcrum.Data(m), q, v, tau).tobytes() == a_py.tobytes()


# ---- contact status names -----------------------------------------------------

def test_status_names_are_the_c_apis(capi):
    assert [capi.fulcrum_contact_status_name(i).decode() for i in range(4)] == STATUS_NAMES
    assert capi.fulcrum_contact_status_name(4) == b"unknown"
    assert capi.fulcrum_contact_status_name(-1) == b"unknown"


def test_sliding_sole_is_reported_sliding(capi):
    # A slab on a 30 deg incline with friction 0.3 slides on its four corners.
    s = fulcrum.Simulation(str(SLAB))
    s.step(s.planned_steps)
    w = s.sole_wrenches[0]
    downhill = np.array([np.cos(np.radians(30)), 0.0, -np.sin(np.radians(30))])
    assert w["points_in_contact"] == 4
    assert s.q[:3] @ downhill > 0.01  # it moved more than 1 cm down the slope in 0.5 s
    assert w["status"] == "sliding"  # was "partial"
    cs = capi.fulcrum_sim_load(str(SLAB).encode(), None, 0)
    assert cs
    try:
        assert capi.fulcrum_sim_step(cs, s.planned_steps) == 0
        status, npts = ctypes.c_int(-1), ctypes.c_int(-1)
        assert capi.fulcrum_sim_sole_wrench(cs, 0, None, None, None, ctypes.byref(status), ctypes.byref(npts)) == 0
    finally:
        capi.fulcrum_sim_free(cs)
    assert (status.value, npts.value) == (2, 4)  # FULCRUM_CONTACT_SLIDING
    assert capi.fulcrum_contact_status_name(status.value).decode() == w["status"]


# ---- one validation of q ----------------------------------------------------------

ZERO_QUAT = r"q\[3:7\]: the base quaternion is zero"


def test_zero_base_quaternion_is_refused_as_in_c(humanoid, capi):
    rng = np.random.default_rng(3)
    q, v, tau = random_state(humanoid, rng)
    q[3:7] = 0.0
    d = fulcrum.Data(humanoid)
    with pytest.raises(fulcrum.Error, match=ZERO_QUAT):
        fulcrum.aba(humanoid, d, q, v, tau)
    with pytest.raises(fulcrum.Error, match=ZERO_QUAT):
        fulcrum.rnea(humanoid, d, q, v, tau)
    with pytest.raises(fulcrum.Error, match=ZERO_QUAT):
        fulcrum.crba(humanoid, d, q)
    with pytest.raises(fulcrum.Error, match=ZERO_QUAT):
        fulcrum.centroidal(humanoid, d, q, v)
    with pytest.raises(fulcrum.Error) as e:
        fulcrum.aba(humanoid, d, q, v, tau)
    cm = capi.fulcrum_model_load_urdf(str(HUMANOID).encode(), 1, None, 0)
    assert cm
    try:
        r, _, msg = c_aba(capi, cm, q, v, tau)
    finally:
        capi.fulcrum_model_free(cm)
    assert r != 0
    assert msg == "fulcrum_aba: " + str(e.value)  # the same message, the C API's prefixed with the function


def test_aba_batch_refuses_a_zero_base_quaternion_in_any_row(humanoid):
    rng = np.random.default_rng(4)
    rows = [random_state(humanoid, rng) for _ in range(5)]
    Q, V, T = (np.array([r[k] for r in rows]) for k in range(3))
    good = fulcrum.aba_batch(humanoid, Q, V, T, threads=2)
    assert np.all(np.isfinite(good))
    Q[3, 3:7] = 0.0
    with pytest.raises(fulcrum.Error, match=r"Q\[3, 3:7\]: the base quaternion is zero"):
        fulcrum.aba_batch(humanoid, Q, V, T, threads=2)


def test_tiny_but_nonzero_quaternion_is_accepted_and_normalised(humanoid):
    rng = np.random.default_rng(5)
    q, v, tau = random_state(humanoid, rng)
    d = fulcrum.Data(humanoid)
    a = fulcrum.aba(humanoid, d, q, v, tau)
    q2 = q.copy()
    q2[3:7] *= 1e-3
    assert np.allclose(fulcrum.aba(humanoid, d, q2, v, tau), a, rtol=1e-9, atol=1e-9)


# ---- thread counts ----------------------------------------------------------------

def test_aba_batch_refuses_absurd_thread_counts(humanoid):
    rng = np.random.default_rng(6)
    rows = [random_state(humanoid, rng) for _ in range(300)]
    Q, V, T = (np.array([r[k] for r in rows]) for k in range(3))
    with pytest.raises(ValueError, match=r"threads = 100000 is out of range \[0, 256\]"):
        fulcrum.aba_batch(humanoid, Q, V, T, threads=100000)
    with pytest.raises(ValueError, match=r"threads = -1 is out of range"):
        fulcrum.aba_batch(humanoid, Q, V, T, threads=-1)
    ref = fulcrum.aba_batch(humanoid, Q, V, T, threads=1)
    assert fulcrum.aba_batch(humanoid, Q, V, T, threads=256).tobytes() == ref.tobytes()


def test_aba_batch_survives_threads_the_system_refuses(tmp_path):
    # The address space limited so that thread stacks cannot be mapped: the
    # threads that do not start run their rows on the calling thread; the
    # process must neither abort nor change the result.
    script = textwrap.dedent(f"""
        import resource, sys
        import numpy as np
        import fulcrum
        m = fulcrum.load_urdf({str(HUMANOID)!r})
        rng = np.random.default_rng(7)
        n = 256
        Q = rng.uniform(-1, 1, (n, m.nq)); Q[:, 3:7] = [1, 0, 0, 0]
        V = rng.uniform(-1, 1, (n, m.nv)); T = rng.uniform(-1, 1, (n, m.nv))
        ref = fulcrum.aba_batch(m, Q, V, T, threads=1)
        with open("/proc/self/status") as f:
            vm = [int(l.split()[1]) * 1024 for l in f if l.startswith("VmSize:")][0]
        resource.setrlimit(resource.RLIMIT_AS, (vm + (48 << 20), resource.RLIM_INFINITY))
        try:
            out = fulcrum.aba_batch(m, Q, V, T, threads=256)
        except MemoryError:
            print("memory error"); sys.exit(3)
        sys.exit(0 if out.tobytes() == ref.tobytes() else 4)
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr[-2000:])


def test_sweep_refuses_absurd_jobs(cli, tmp_path):
    with pytest.raises(fulcrum.Error, match=r"jobs = 100000 is out of range \[0, 256\]"):
        fulcrum.sweep(str(GRID), jobs=100000)
    r = subprocess.run([cli, "sweep", str(GRID), "--out", str(tmp_path / "s"), "--jobs", "100000", "-q"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode != 0 and r.returncode > 0  # an error exit, not a signal
    assert "--jobs" in r.stderr and "100000" in r.stderr and "256" in r.stderr, r.stderr
    assert not (tmp_path / "s" / "results.csv").exists()
