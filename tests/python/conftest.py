"""Shared fixtures of the Python module's tests (run by ctest as python.*).

Environment (set by bindings/python/CMakeLists.txt): PYTHONPATH=<build>/python,
FULCRUM_SOURCE_DIR (the source tree), FULCRUM_CLI (the fulcrum executable).
"""
import os
import pathlib

import numpy as np
import pytest

import fulcrum

SOURCE_DIR = pathlib.Path(os.environ.get("FULCRUM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
HUMANOID = SOURCE_DIR / "robots" / "models" / "humanoid26.urdf"
PENDULUM = SOURCE_DIR / "robots" / "models" / "paper_pendulum.urdf"
DATA = SOURCE_DIR / "tests" / "data" / "python"


IN_CI = os.environ.get("CI") == "true"


def skip_or_fail(reason):
    """Skips the test, or fails it under CI=true: in CI a missing dependency is an error, not a skip."""
    if IN_CI:
        pytest.fail(f"{reason} (CI=true: a missing dependency is a failure, not a skip)", pytrace=False)
    pytest.skip(reason)


def import_or_skip(module, reason):
    """pytest.importorskip, but a failure under CI=true."""
    try:
        return __import__(module)
    except ImportError:
        skip_or_fail(reason)


def random_state(model, rng):
    """A random configuration (unit base quaternion), velocity and torque."""
    q = rng.uniform(-1.0, 1.0, model.nq)
    if model.floating:
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
    v = rng.uniform(-1.0, 1.0, model.nv)
    tau = rng.uniform(-5.0, 5.0, model.nv)
    if model.floating:
        tau[:6] = 0.0  # the free-flyer is passive
    return q, v, tau


@pytest.fixture(scope="session")
def humanoid():
    return fulcrum.load_urdf(str(HUMANOID), floating=True)


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("FULCRUM_CLI")
    if not path or not os.path.exists(path):
        skip_or_fail("FULCRUM_CLI is not set to the fulcrum executable")
    return path
