"""Fulcrum: whole-body dynamics of humanoid robots, from Python.

The rigid-body algorithms on a Model loaded from URDF::

    import fulcrum, numpy as np
    m = fulcrum.load_urdf("robots/models/humanoid26.urdf", floating=True)
    d = fulcrum.Data(m)
    q = m.neutral(); v = np.zeros(m.nv)
    ddq = fulcrum.aba(m, d, q, v, np.zeros(m.nv))

YAML scenarios (docs/scenarios.md), stepped from Python or run with their
outputs::

    s = fulcrum.Simulation("scenarios/pendulum_free_fall_2dof.yaml")
    s.step(s.planned_steps); print(s.state_hash)
    summary = fulcrum.run_scenario("scenarios/humanoid_kick.yaml", "out/kick")

Sweeps of scenario variants (docs/sweeps.md), on local threads or on a Dask
cluster, with the rows of `fulcrum sweep`::

    rows = fulcrum.sweep("scenarios/sweeps/backdrive_map.yaml", out_dir="out/map")

Every failure of the engine raises fulcrum.Error (a RuntimeError) with the
one-line message the fulcrum command-line tool prints; arrays of the wrong
shape raise ValueError naming the expected shape. See docs/embedding.md.
"""

import json as _json
import os as _os
import warnings as _warnings

from ._fulcrum import (  # noqa: F401  (re-exports)
    Data,
    Error,
    Model,
    Simulation,
    __version__,
    aba,
    aba_batch,
    centroidal,
    crba,
    load_urdf,
    rnea,
)
from ._fulcrum import _run_scenario, _sweep_info, _sweep_rows, _view

__all__ = [
    "Data",
    "Error",
    "Model",
    "Simulation",
    "__version__",
    "aba",
    "aba_batch",
    "centroidal",
    "crba",
    "load_urdf",
    "rnea",
    "run_scenario",
    "sweep",
    "view",
]


def run_scenario(path, out_dir, duration=None):
    """Runs a YAML scenario as `fulcrum run PATH --out OUT_DIR --quiet` does.

    Writes OUT_DIR/run.flog, signals.csv, sticks.csv and summary.json and returns
    the contents of summary.json as a dict. `duration` [s] replaces the
    scenario's (as --duration). A run that diverges still writes its outputs
    (summary "fell_reason": "diverged") and gives a RuntimeWarning with the
    message, as the CLI's warning.
    """
    path = _os.fspath(path)
    out_dir = _os.fspath(out_dir)
    _files, error = _run_scenario(path, out_dir, None if duration is None else float(duration))
    if error:
        _warnings.warn(f"{path}: the simulation diverged: {error} (the outputs hold the steps before)",
                       RuntimeWarning, stacklevel=2)
    with open(_os.path.join(out_dir, "summary.json"), encoding="utf-8") as f:
        return _json.load(f)


# ---- sweeps (docs/sweeps.md) -------------------------------------------------


def view(run_dir, out_html=None, fps=60.0, signals=None, viewer_dir=None, replay=True):
    """Writes the replay page of a run as `fulcrum view RUN_DIR --out OUT_HTML` does.

    RUN_DIR is a `fulcrum run` output folder (or a .flog); OUT_HTML defaults to
    RUN_DIR/view.html. `signals`: signal names to plot (a list or a
    comma-separated string) instead of the default plots; `viewer_dir`: the
    folder with the page's src/ and node_modules/ (default $FULCRUM_VIEWER_DIR,
    else the installed share/fulcrum/viewer). Each warning of the CLI is a
    UserWarning. The contact points' statuses come from a replay of the run,
    as the CLI's (it costs the run's simulation time again); with
    replay=False, or when the run cannot be replayed here, they are estimated
    from the logged counts with a warning (docs/viewer.md). Returns the path
    written. A bad folder, log or file raises fulcrum.Error with the CLI's
    message; a bad fps or signal list raises ValueError.
    """
    if signals is not None and not isinstance(signals, str):
        signals = ",".join(signals)
    path, _bytes, _frames, warnings = _view(_os.fspath(run_dir), "" if out_html is None else _os.fspath(out_html),
                                            float(fps), signals or "", "" if viewer_dir is None else _os.fspath(viewer_dir),
                                            bool(replay))
    for w in warnings:
        _warnings.warn(w, UserWarning, stacklevel=2)
    return path


def _sweep_source(spec_or_path):
    """(YAML text, name in messages, folder the base path starts from)."""
    if isinstance(spec_or_path, dict):
        # JSON is YAML: a dict spec needs no YAML library. A relative base
        # path starts from the current folder.
        return _json.dumps(spec_or_path), "<sweep dict>", _os.getcwd()
    path = _os.fspath(spec_or_path)
    if not _os.path.isfile(path):
        raise Error(f"{path}: cannot open sweep file: no such file")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    return text, _os.path.basename(path), _os.path.dirname(_os.path.abspath(path))


def _sweep_batch(text, source, base_dir, indices):
    """One Dask task: the variants `indices` in this worker process, one
    thread (a pure function of its arguments but for the wall times). The
    client checked the sweep's values; the task does not again."""
    return _sweep_rows(text, source, base_dir, list(indices), 1, False)


def _typed(text, metric):
    if text == "":
        return None
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def _row_dict(info, row):
    index, values, metrics, state_hash, error, wall, _steps, _line = row
    d = {"index": index}
    for k, v in zip(info["parameters"], values):
        d[k] = _typed(v, False)
    for k, v in zip(info["metrics"], metrics):
        d[k] = _typed(v, True)
    d["state_hash"] = state_hash
    d["error"] = error
    d["wall_time_s"] = wall
    return d


def _write_results(out_dir, header, rows):
    _os.makedirs(out_dir, exist_ok=True)
    path = _os.path.join(out_dir, "results.csv")
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8", newline="") as f:
        f.write(header)
        for row in rows:
            f.write(row[7])
    _os.replace(tmp, path)


def sweep(spec_or_path, out_dir=None, jobs=0, client=None, batch_size=None, yes=False):
    """Runs every variant of a sweep and returns one dict per variant, in index order.

    `spec_or_path`: a sweep file, or the sweep as a dict (the file's YAML as
    Python values). Each dict holds "index", the swept keys, the metrics,
    "state_hash", "error" ("" when the variant ran to its end) and
    "wall_time_s". With `out_dir`, also writes OUT_DIR/results.csv, the file
    `fulcrum sweep` writes (the same bytes but for the wall_time_s column).

    client=None: local threads (`jobs`, 0 = all cores), the GIL released.
    A dask.distributed Client: batches of `batch_size` variants (default: four
    batches per worker thread) are tasks, each run in a worker process on one
    thread; a task of a lost worker is run again by Dask (same rows). Raises
    fulcrum.Error on a bad sweep (one line naming the key), and when the sweep
    has more variants than its max_variants unless `yes`.
    """
    text, source, base_dir = _sweep_source(spec_or_path)
    info = _sweep_info(text, source, base_dir, bool(yes))
    n = info["count"]
    if client is None:
        rows = _sweep_rows(text, source, base_dir, list(range(n)), int(jobs), False)  # checked by _sweep_info
    else:
        if batch_size is None:
            threads = max(1, sum(client.nthreads().values()))
            batch_size = max(1, -(-n // (4 * threads)))
        batches = [list(range(a, min(n, a + int(batch_size)))) for a in range(0, n, int(batch_size))]
        futures = client.map(_sweep_batch, [text] * len(batches), [source] * len(batches),
                             [base_dir] * len(batches), batches, pure=True)
        rows = [row for batch in client.gather(futures) for row in batch]
        if [r[0] for r in rows] != list(range(n)):
            raise Error(f"{source}: the cluster returned the variants out of order or incomplete")
    if out_dir is not None:
        _write_results(_os.fspath(out_dir), info["header"], rows)
    return [_row_dict(info, r) for r in rows]
