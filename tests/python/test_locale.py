"""Numbers do not depend on the process locale: a Python host that calls
locale.setlocale(LC_ALL, ...) with a comma-decimal locale (de_DE.UTF-8) loads,
runs and writes scenarios exactly as under "C", and `fulcrum run` under
LC_ALL=de_DE.UTF-8 writes the same bytes as under LC_ALL=C. The locale comes
from scripts/setup.sh; without it the tests skip (fail under CI=true)."""
import json
import locale
import os
import pathlib
import subprocess

import pytest

import fulcrum
from conftest import HUMANOID, SOURCE_DIR, skip_or_fail

COMMA = "de_DE.UTF-8"
SCENARIO = SOURCE_DIR / "scenarios" / "pendulum_moving_floor_2dof.yaml"


def outputs(folder):
    """Every file of a run folder: name -> bytes (summary.json without its wall time)."""
    out = {}
    for p in sorted(pathlib.Path(folder).iterdir()):
        data = p.read_bytes()
        if p.name == "summary.json":
            j = json.loads(data)
            j.pop("wall_time_s", None)
            data = json.dumps(j, sort_keys=True).encode()
        out[p.name] = data
    return out


def run_all(tmp, tag):
    s = fulcrum.Simulation(str(SCENARIO), duration=0.3)
    s.step(s.planned_steps)
    files = fulcrum.run_scenario(str(SCENARIO), str(tmp / tag), duration=0.3)
    m = fulcrum.load_urdf(str(HUMANOID))
    return s.state_hash, s.dt, outputs(tmp / tag), m.mass, files


@pytest.fixture
def comma_locale():
    saved = locale.setlocale(locale.LC_ALL)
    try:
        locale.setlocale(locale.LC_ALL, COMMA)
    except locale.Error:
        skip_or_fail(f"{COMMA} is not installed (scripts/setup.sh generates it with localedef)")
    assert locale.localeconv()["decimal_point"] == ",", "the locale has no decimal comma: the test would prove nothing"
    yield
    locale.setlocale(locale.LC_ALL, saved)


def test_python_host_with_a_comma_locale(tmp_path, comma_locale):
    locale.setlocale(locale.LC_ALL, "C")
    h_c, dt_c, out_c, mass_c, _ = run_all(tmp_path, "c")
    locale.setlocale(locale.LC_ALL, COMMA)
    # Failed before: "physics.dt: expected a finite number, got '0.00025'".
    h_de, dt_de, out_de, mass_de, _ = run_all(tmp_path, "de")
    assert (h_de, dt_de, mass_de) == (h_c, dt_c, mass_c)
    assert dt_de == 0.00025
    assert sorted(out_de) == sorted(out_c) and len(out_c) >= 3
    for name in out_c:
        assert out_de[name] == out_c[name], name


def test_cli_under_lc_all_comma_writes_the_same_bytes(tmp_path, cli):
    try:
        locale.setlocale(locale.LC_ALL, COMMA)
        locale.setlocale(locale.LC_ALL, "C")
    except locale.Error:
        skip_or_fail(f"{COMMA} is not installed (scripts/setup.sh generates it with localedef)")
    runs = {}
    for tag, lc in (("c", "C"), ("de", COMMA)):
        env = dict(os.environ, LC_ALL=lc, LANG=lc)
        r = subprocess.run([cli, "run", str(SCENARIO), "--duration", "0.3", "--out", str(tmp_path / tag), "-q"],
                           env=env, capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, (lc, r.stderr)
        runs[tag] = outputs(tmp_path / tag)
    assert sorted(runs["de"]) == sorted(runs["c"]) and "signals.csv" in runs["c"]
    for name in runs["c"]:
        assert runs["de"][name] == runs["c"][name], name
