"""fulcrum.sweep (docs/sweeps.md): local threads, the CLI's file, and a Dask
LocalCluster (two worker processes on the loopback), also with a worker killed
while its tasks run. The sweep is tests/data/sweeps/pendulum_grid.yaml (12
variants of 0.5 s)."""
import csv
import os
import shutil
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


# ---- the inputs bundle, streaming and resume (docs/sweeps.md) -------------------

PENDULUM_BASE = SOURCE_DIR / "scenarios" / "pendulum_moving_floor_2dof.yaml"
RESUME = SOURCE_DIR / "tests" / "data" / "sweeps" / "pendulum_resume.yaml"


def copy_inputs(folder, mass="12.0"):
    """A sweep of 4 variants (0.5 s) whose every input is in `folder`: sweep.yaml,
    scenario.yaml (its base) and robot.urdf (paper_pendulum.urdf, the upper
    link's mass `mass`). Returns the sweep's path."""
    folder.mkdir(parents=True, exist_ok=True)
    base = PENDULUM_BASE.read_text().replace("urdf: ../robots/models/paper_pendulum.urdf", "urdf: robot.urdf")
    assert "urdf: robot.urdf" in base
    (folder / "scenario.yaml").write_text(base)
    set_mass(folder, mass)
    (folder / "sweep.yaml").write_text(
        "base: scenario.yaml\nset:\n  physics.duration: 0.5\nparameters:\n"
        "  - key: ground.amplitude_deg\n    values: [0, 20]\n"
        "  - key: controller.balance.kind\n    values: [1dof, 2dof]\n"
        "metrics: [fell, foot_lift_time_s, torque_rms_error]\n")
    return folder / "sweep.yaml"


def set_mass(folder, mass):
    urdf = (SOURCE_DIR / "robots" / "models" / "paper_pendulum.urdf").read_text()
    assert urdf.count('<mass value="12.0"/>') == 1
    (folder / "robot.urdf").write_text(urdf.replace('<mass value="12.0"/>', f'<mass value="{mass}"/>'))


def interrupt(out_dir, rows):
    """Makes OUT_DIR/results.csv the partial file of a sweep stopped after
    `rows` rows and half of the next (as a killed `fulcrum sweep` leaves it).
    Returns the kept bytes."""
    data = (out_dir / "results.csv").read_bytes()
    lines = data.splitlines(keepends=True)
    kept = b"".join(lines[:1 + rows])
    (out_dir / "results.csv.partial").write_bytes(kept + lines[1 + rows][:7])
    (out_dir / "results.csv").unlink()
    return kept


def hold_worker(name):
    """A task that keeps its worker's thread until the distributed.Event `name` is set."""
    import distributed
    return distributed.Event(name).wait(120)


def scheduler_keys(dask_scheduler):
    return [str(k) for k in dask_scheduler.tasks]


def test_workers_never_open_the_clients_files(client, tmp_path):
    """The tasks run after the sweep, its base scenario and its URDF are deleted:
    the workers get every input in the bundle, none by the client's paths."""
    import distributed
    sweep = copy_inputs(tmp_path / "inputs")
    want = without_wall(fulcrum.sweep(str(sweep), jobs=2))
    assert len(want) == 4 and all(r["error"] == "" for r in want)
    event = distributed.Event("fulcrum-test-hold", client=client)
    event.clear()
    workers = sorted(client.nthreads())
    holds = [client.submit(hold_worker, "fulcrum-test-hold", workers=[w], pure=False) for w in workers]
    result = {}

    def run():
        try:
            result["rows"] = fulcrum.sweep(str(sweep), client=client, batch_size=1)
        except Exception as e:  # noqa: BLE001 (reported below)
            result["error"] = e

    try:
        deadline = time.time() + 60
        while time.time() < deadline and sum(len(v) for v in client.processing().values()) < len(workers):
            time.sleep(0.01)
        held = sum(len(v) for v in client.processing().values()) == len(workers)
        t = threading.Thread(target=run)
        t.start()
        submitted = False
        while time.time() < deadline and t.is_alive() and not submitted:
            submitted = sum(k.startswith("_sweep_batch") for k in client.run_on_scheduler(scheduler_keys)) == 4
            time.sleep(0.01)
        # The four tasks wait behind the holds: remove every file, then let them run.
        shutil.rmtree(tmp_path / "inputs")
    finally:
        event.set()
    t.join(120)
    assert held and submitted, "the tasks were not all submitted while the workers were held"
    client.gather(holds)
    assert "error" not in result, result.get("error")
    assert without_wall(result["rows"]) == want


def test_task_keys_follow_the_model_bytes(client, tmp_path):
    """pure=True is true: the URDF changed at the same path (the upper link's
    mass 12 -> 13 kg) gives other task keys and other rows, equal to the
    local rows of the changed model."""
    import distributed
    sweep = copy_inputs(tmp_path)
    with distributed.get_task_stream(client) as ts_a:
        rows_a = fulcrum.sweep(str(sweep), client=client, batch_size=2)
    set_mass(tmp_path, "13.0")
    with distributed.get_task_stream(client) as ts_b:
        rows_b = fulcrum.sweep(str(sweep), client=client, batch_size=2)
    keys_a = {str(t["key"]) for t in ts_a.data if str(t["key"]).startswith("_sweep_batch")}
    keys_b = {str(t["key"]) for t in ts_b.data if str(t["key"]).startswith("_sweep_batch")}
    assert len(keys_a) == 2 and len(keys_b) == 2
    assert not keys_a & keys_b
    hashes_a = [r["state_hash"] for r in rows_a]
    hashes_b = [r["state_hash"] for r in rows_b]
    assert all(h.startswith("0x") for h in hashes_a + hashes_b)
    assert all(a != b for a, b in zip(hashes_a, hashes_b))
    assert without_wall(rows_b) == without_wall(fulcrum.sweep(str(sweep), jobs=2))


def test_resume_after_the_client_dies(client, tmp_path):
    """A client process streaming a sweep into OUT_DIR is killed (SIGKILL) after
    a few rows; resume=True keeps its complete rows (byte for byte, wall times
    too: not run again) and the final results.csv equals an uninterrupted
    run's but for wall_time_s. 48 variants of 1 s, batches of one."""
    out = tmp_path / "out"
    script = ("import sys, distributed, fulcrum\n"
              "c = distributed.Client(sys.argv[1])\n"
              "fulcrum.sweep(sys.argv[2], out_dir=sys.argv[3], client=c, batch_size=1)\n")
    proc = subprocess.Popen([sys.executable, "-c", script, client.scheduler.address, str(RESUME), str(out)])
    part = out / "results.csv.partial"
    deadline = time.time() + 120
    try:
        while time.time() < deadline and proc.poll() is None:
            if part.exists() and part.read_bytes().count(b"\n") >= 1 + 4:
                break
            time.sleep(0.005)
    finally:
        proc.kill()
        proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the sweep ended before its client could be killed"
    assert not (out / "results.csv").exists()
    assert (out / "results.inputs").read_text().startswith("fulcrum sweep inputs 0x")
    data = part.read_bytes()
    kept = data[:data.rfind(b"\n") + 1]
    k = kept.count(b"\n") - 1
    assert 4 <= k < 48
    rows = fulcrum.sweep(str(RESUME), out_dir=out, client=client, batch_size=2, resume=True)
    assert [r["index"] for r in rows] == list(range(48))
    final = (out / "results.csv").read_bytes()
    assert final.startswith(kept)
    assert not part.exists()
    fulcrum.sweep(str(RESUME), out_dir=tmp_path / "whole", jobs=2)
    assert csv_without_wall(out / "results.csv") == csv_without_wall(tmp_path / "whole" / "results.csv")
    assert without_wall(rows) == without_wall(fulcrum.sweep(str(RESUME), jobs=2))


def test_resume_refuses_other_inputs(tmp_path):
    """A partial file of a sweep whose model changed since (the same path, the
    upper link 12 -> 13 kg) is refused, naming the file; the unchanged inputs
    resume."""
    sweep = copy_inputs(tmp_path / "inputs")
    out = tmp_path / "out"
    fulcrum.sweep(str(sweep), out_dir=out)
    whole = csv_without_wall(out / "results.csv")
    kept = interrupt(out, 2)
    set_mass(tmp_path / "inputs", "13.0")
    with pytest.raises(fulcrum.Error, match=r"results\.csv\.partial: its rows come from other inputs .*the sweep file, "
                                            r"the base scenario or its model changed"):
        fulcrum.sweep(str(sweep), out_dir=out, resume=True)
    assert (out / "results.csv.partial").read_bytes().startswith(kept)  # left as it was
    set_mass(tmp_path / "inputs", "12.0")
    rows = fulcrum.sweep(str(sweep), out_dir=out, resume=True)
    assert (out / "results.csv").read_bytes().startswith(kept)
    assert csv_without_wall(out / "results.csv") == whole
    assert [r["index"] for r in rows] == [0, 1, 2, 3]
    # A complete results.csv resumes to itself; without out_dir there is nothing to resume.
    assert without_wall(fulcrum.sweep(str(sweep), out_dir=out, resume=True)) == without_wall(rows)
    with pytest.raises(ValueError, match="resume=True needs out_dir"):
        fulcrum.sweep(str(sweep), resume=True)


def test_cli_and_python_resume_each_other(tmp_path, cli):
    """A sweep interrupted in Python resumes with `fulcrum sweep --resume`, and
    one interrupted in the CLI resumes with fulcrum.sweep(resume=True): the
    same partial file and the same results.inputs (sweepInputsHash)."""
    whole = tmp_path / "whole"
    subprocess.run([cli, "sweep", str(GRID), "--out", str(whole), "--quiet"], check=True)
    want = csv_without_wall(whole / "results.csv")
    py = tmp_path / "py"
    fulcrum.sweep(str(GRID), out_dir=py)
    assert (py / "results.inputs").read_bytes() == (whole / "results.inputs").read_bytes()
    kept = interrupt(py, 5)
    subprocess.run([cli, "sweep", str(GRID), "--out", str(py), "--resume", "--quiet"], check=True)
    assert (py / "results.csv").read_bytes().startswith(kept)
    assert csv_without_wall(py / "results.csv") == want
    kept = interrupt(whole, 7)
    rows = fulcrum.sweep(str(GRID), out_dir=whole, resume=True)
    assert (whole / "results.csv").read_bytes().startswith(kept)
    assert csv_without_wall(whole / "results.csv") == want
    assert len(rows) == 12
