"""fulcrum.sweep (docs/sweeps.md): local threads, the CLI's file, and a Dask
LocalCluster (two worker processes on the loopback), also with a worker killed
while its tasks run. The sweep is tests/data/sweeps/pendulum_grid.yaml (12
variants of 0.5 s)."""
import csv
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import fulcrum
from conftest import SOURCE_DIR, import_or_skip, skip_or_fail

GRID = SOURCE_DIR / "tests" / "data" / "sweeps" / "pendulum_grid.yaml"


def without_wall(rows):
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]


def csv_without_wall(path):
    with open(path, newline="", encoding="utf-8") as f:
        return [row[:-1] for row in csv.reader(f)]


@pytest.fixture(scope="module")
def local_rows():
    return fulcrum.sweep(str(GRID), jobs=2)


def test_local_rows_are_real_and_thread_independent(local_rows):
    assert [r["index"] for r in local_rows] == list(range(12))
    assert local_rows[11]["ground.amplitude_deg"] == 20
    assert local_rows[11]["ground.frequency_hz"] == 2.0
    assert local_rows[11]["controller.balance.kind"] == "2dof"
    assert all(r["error"] == "" and r["fell"] is False for r in local_rows)
    # 10 distinct states: on a level floor (amplitude 0) the frequency changes nothing.
    assert len({r["state_hash"] for r in local_rows}) == 10
    assert local_rows[0]["state_hash"] == local_rows[2]["state_hash"]
    assert all(isinstance(r["torque_rms_error"], float) for r in local_rows)
    assert without_wall(fulcrum.sweep(str(GRID), jobs=1)) == without_wall(local_rows)


def test_dict_spec_and_bad_spec(local_rows):
    spec = {
        "base": str(SOURCE_DIR / "scenarios" / "pendulum_moving_floor_2dof.yaml"),
        "set": {"physics.duration": 0.5},
        "parameters": [{"key": "ground.amplitude_deg", "values": [20]}, {"key": "ground.frequency_hz", "values": [2]},
                       {"key": "controller.balance.kind", "values": ["2dof"]}],
        "metrics": ["fell", "foot_lift_time_s", "torque_rms_error", "fell_reason"],
    }
    (row,) = fulcrum.sweep(spec)
    assert row["state_hash"] == local_rows[11]["state_hash"]
    spec["parameters"][0]["key"] = "ground.amplitude"
    with pytest.raises(fulcrum.Error, match=r"^<sweep dict>: ground.amplitude = 20: .*ground.amplitude: unknown key"):
        fulcrum.sweep(spec)


def test_python_file_equals_cli_file(tmp_path, local_rows):
    fulcrum.sweep(str(GRID), out_dir=tmp_path / "py")
    cli = os.environ.get("FULCRUM_CLI")
    if not cli:
        skip_or_fail("FULCRUM_CLI is not set (run through ctest)")
    subprocess.run([cli, "sweep", str(GRID), "--out", str(tmp_path / "cli"), "--quiet"], check=True)
    py = csv_without_wall(tmp_path / "py" / "results.csv")
    assert py == csv_without_wall(tmp_path / "cli" / "results.csv")
    assert len(py) == 13


def test_plot_sweep_figures(tmp_path):
    fulcrum.sweep(str(GRID), out_dir=tmp_path)
    script = str(SOURCE_DIR / "scripts" / "plot_sweep.py")
    res = str(tmp_path / "results.csv")
    subprocess.run([sys.executable, script, res, "--x", "ground.frequency_hz", "--y", "ground.amplitude_deg",
                    "--metric", "torque_rms_error", "--by", "controller.balance.kind", "--out", str(tmp_path / "map.svg")],
                   check=True, capture_output=True)
    svg = (tmp_path / "map.svg").read_text()
    assert "<svg" in svg and "torque_rms_error" in svg and "controller.balance.kind = 2dof" in svg
    subprocess.run([sys.executable, script, res, "--x", "ground.amplitude_deg", "--metric", "foot_lift_time_s",
                    "--by", "controller.balance.kind", "--where", "ground.frequency_hz=2", "--out", str(tmp_path / "l.png")],
                   check=True, capture_output=True)
    assert (tmp_path / "l.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # A parameter left free (frequency) without --where or --mean is an error, not a wrong figure.
    bad = subprocess.run([sys.executable, script, res, "--x", "ground.amplitude_deg", "--metric", "foot_lift_time_s",
                          "--by", "controller.balance.kind", "--out", str(tmp_path / "x.png")], capture_output=True, text=True)
    assert bad.returncode != 0 and "several rows per" in bad.stderr
    assert not (tmp_path / "x.png").exists()


@pytest.fixture(scope="module")
def client():
    # Only the Dask tests skip without dask.distributed (a failure under CI=true); the ones above run.
    distributed = import_or_skip("distributed", "dask.distributed is not installed (Debian: python3-distributed)")
    cluster = distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1, host="127.0.0.1",
                                       dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_local_cluster_rows_equal_local_rows(client, local_rows, tmp_path):
    rows = fulcrum.sweep(str(GRID), out_dir=tmp_path, client=client, batch_size=2)
    assert without_wall(rows) == without_wall(local_rows)
    fulcrum.sweep(str(GRID), out_dir=tmp_path / "local")
    assert csv_without_wall(tmp_path / "results.csv") == csv_without_wall(tmp_path / "local" / "results.csv")


def test_killed_worker_loses_no_variant(client):
    """A worker process killed (SIGKILL) while it runs a batch: Dask runs the
    batch again on a live worker; the rows are complete and equal the local
    run's. 48 variants of 1 s in batches of 2 (tests/data/sweeps/pendulum_resume.yaml)."""
    sweep = SOURCE_DIR / "tests" / "data" / "sweeps" / "pendulum_resume.yaml"
    want = without_wall(fulcrum.sweep(str(sweep), jobs=2))
    pids = client.run(os.getpid)  # {worker address: pid}
    assert len(pids) == 2
    victim_addr, victim = sorted(pids.items())[0]
    result = {}

    def run():
        try:
            result["rows"] = fulcrum.sweep(str(sweep), client=client, batch_size=2)
        except Exception as e:  # noqa: BLE001 (reported below)
            result["error"] = e

    t = threading.Thread(target=run)
    t.start()
    killed_busy = False
    deadline = time.time() + 60
    while time.time() < deadline and t.is_alive():
        if client.processing().get(victim_addr):
            os.kill(victim, signal.SIGKILL)
            killed_busy = True
            break
        time.sleep(0.005)
    t.join(180)
    assert killed_busy, "the sweep ended before a worker could be killed while busy"
    assert "error" not in result, result.get("error")
    assert [r["index"] for r in result["rows"]] == list(range(48))
    assert without_wall(result["rows"]) == want
    # The nanny started a new worker process in place of the killed one.
    client.wait_for_workers(2, timeout=60)
    assert victim not in client.run(os.getpid).values()
