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

import csv as _csv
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
from ._fulcrum import _run_scenario, _sweep_bundle, _sweep_rows, _view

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


def _sweep_batch(bundle, indices):
    """One Dask task: the variants `indices` in this worker process, one
    thread, from the bundle alone (the sweep text and the bytes of every file
    its rows depend on; the worker opens no file). A pure function of its
    arguments but for the wall times. The client checked the sweep's values;
    the task checks only that the files give the bundle's inputs hash."""
    text, source, base_dir, files, inputs = bundle
    return _sweep_rows(text, source, base_dir, files, list(indices), 1, inputs)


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


class _Results:
    """OUT_DIR/results.csv.partial and OUT_DIR/results.inputs, written and
    resumed as `fulcrum sweep --out OUT_DIR [--resume]` does (apps/cli/
    sweep_command.cpp): the inputs record first, then the header, then each
    row in index order in one write as soon as it and every row before it are
    in; at the end synced and renamed to results.csv. A sweep started here
    resumes with the CLI and the other way round."""

    def __init__(self, out_dir, info, resume):
        self.info = info
        self.final = _os.path.join(out_dir, "results.csv")
        self.part = self.final + ".partial"
        self.inputs_path = _os.path.join(out_dir, "results.inputs")
        self.kept = []  # the rows of a resumed file, as _sweep_rows gives them
        self.complete = False  # resume of a complete results.csv: nothing to run
        self.fd = None
        header = info["header"].encode()
        keep = 0
        if resume and _os.path.exists(self.part):
            self._check_inputs(self.part)
            data = _read(self.part)
            if not (len(data) < len(header) and header.startswith(data)):  # else killed while writing the header
                keep = self._complete_rows(self.part, data, header)
            if len(self.kept) > info["count"]:
                raise Error(f"{self.part}: has more rows than the sweep has variants")
        elif resume and _os.path.exists(self.final):
            self._check_inputs(self.final)
            data = _read(self.final)
            if self._complete_rows(self.final, data, header) == len(data) and len(self.kept) == info["count"]:
                self.complete = True
                return
            raise Error(f"{self.final}: not this sweep's complete results; remove it or pass resume=False")
        if keep == 0:
            _write_atomic(self.inputs_path, info["inputs"].encode())  # before the first row
        self.fd = _os.open(self.part, _os.O_WRONLY | _os.O_CREAT | getattr(_os, "O_CLOEXEC", 0), 0o644)
        _os.ftruncate(self.fd, keep)  # drop a trailing partial line (or start afresh)
        _os.lseek(self.fd, 0, _os.SEEK_END)
        if keep == 0:
            self._write(header)
        self.next = len(self.kept)
        self.pending = {}

    def _check_inputs(self, results):
        try:
            have = _read(self.inputs_path).decode(errors="replace")
        except FileNotFoundError:
            raise Error(f"{results}: no {self.inputs_path} beside it (the hash of the inputs its rows came from); "
                        "remove the results or pass resume=False") from None
        if have != self.info["inputs"]:
            raise Error(f"{results}: its rows come from other inputs ({have.strip()}, this sweep has "
                        f"{self.info['inputs'].strip()}): the sweep file, the base scenario or its model changed; "
                        "remove it or pass resume=False")

    def _complete_rows(self, path, data, header):
        """Keeps the lines after the header that end in a newline and whose
        index is their position; returns the bytes they and the header take."""
        if not data.startswith(header):
            raise Error(f"{path}: its header is not this sweep's (another sweep file?); remove it or pass resume=False")
        pos = len(header)
        np_, nm = len(self.info["parameters"]), len(self.info["metrics"])
        while True:
            nl = data.find(b"\n", pos)
            if nl < 0:
                return pos
            line = data[pos:nl + 1].decode()
            k = len(self.kept)
            if not line.startswith(f"{k},"):
                raise Error(f"{path}: row {k + 1} is not variant {k}; remove the file or pass resume=False")
            (f,) = list(_csv.reader([line]))
            if len(f) != 1 + np_ + nm + 3:
                raise Error(f"{path}: row {k + 1} has {len(f)} fields, expected {1 + np_ + nm + 3}; remove the file "
                            "or pass resume=False")
            self.kept.append((k, f[1:1 + np_], f[1 + np_:1 + np_ + nm], f[-3], f[-2], float(f[-1]), 0, line))
            pos = nl + 1

    def _write(self, b):
        view = memoryview(b)
        while view:
            view = view[_os.write(self.fd, view):]

    def add(self, row):
        """Files a row; writes every row now complete in index order."""
        self.pending[row[0]] = row
        while self.next in self.pending:
            self._write(self.pending.pop(self.next)[7].encode())
            self.next += 1

    def finish(self):
        _os.fsync(self.fd)
        _os.close(self.fd)
        self.fd = None
        _os.replace(self.part, self.final)

    def close(self):
        if self.fd is not None:
            _os.close(self.fd)
            self.fd = None


def _read(path):
    with open(path, "rb") as f:
        return f.read()


def _write_atomic(path, data):
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        _os.fsync(f.fileno())
    _os.replace(tmp, path)


def _dask_rows(client, bundle, todo, batch_size, add):
    """Runs the variants `todo` as Dask tasks; add(row) per row as each task completes."""
    from distributed import as_completed

    if batch_size is None:
        threads = max(1, sum(client.nthreads().values()))
        batch_size = max(1, -(-len(todo) // (4 * threads)))
    batch_size = int(batch_size)
    batches = [todo[a:a + batch_size] for a in range(0, len(todo), batch_size)]
    # The bundle once on every worker (a worker that joins later gets it from
    # one that has it), keyed by its content: each task's key is a hash of the
    # bundle's bytes and its indices, so pure=True holds.
    (data,) = client.scatter([bundle], broadcast=True, hash=True)
    futures = client.map(_sweep_batch, [data] * len(batches), batches, pure=True)
    try:
        for future in as_completed(futures):
            for row in future.result():
                add(row)
    finally:
        client.cancel(futures)


def sweep(spec_or_path, out_dir=None, jobs=0, client=None, batch_size=None, yes=False, resume=False):
    """Runs every variant of a sweep and returns one dict per variant, in index order.

    `spec_or_path`: a sweep file, or the sweep as a dict (the file's YAML as
    Python values). Each dict holds "index", the swept keys, the metrics,
    "state_hash", "error" ("" when the variant ran to its end) and
    "wall_time_s".

    The files the rows depend on (the sweep, the base scenario, every model
    file the variants load) are read once, here, into a bundle hashed by
    content; the variants run from the bundle alone.

    With `out_dir`, the rows are written as they complete to
    OUT_DIR/results.csv.partial (in index order) beside OUT_DIR/results.inputs
    (the hash of the inputs), and at the end renamed to OUT_DIR/results.csv,
    the file `fulcrum sweep` writes (the same bytes but for the wall_time_s
    column). `resume=True` keeps the rows of a partial file (of this module or
    of `fulcrum sweep`) and runs only the others; a partial file of other
    inputs raises fulcrum.Error naming it.

    client=None: local threads (`jobs`, 0 = all cores), the GIL released.
    A dask.distributed Client: batches of `batch_size` variants (default: four
    batches per worker thread) are tasks, each run in a worker process on one
    thread from the bundle (scattered to every worker; the workers open no
    file of the client); a task of a lost worker is run again by Dask (same
    rows). Raises fulcrum.Error on a bad sweep (one line naming the key), and
    when the sweep has more variants than its max_variants unless `yes`.
    """
    text, source, base_dir = _sweep_source(spec_or_path)
    info, bundle = _sweep_bundle(text, source, base_dir, bool(yes))
    n = info["count"]
    if resume and out_dir is None:
        raise ValueError("resume=True needs out_dir (the folder of the results to resume)")
    results = None
    if out_dir is not None:
        out_dir = _os.fspath(out_dir)
        _os.makedirs(out_dir, exist_ok=True)
        results = _Results(out_dir, info, bool(resume))
        if results.complete:
            return [_row_dict(info, r) for r in results.kept]
    try:
        kept = results.kept if results else []
        todo = list(range(len(kept), n))
        rows = {}

        def add(row):
            rows[row[0]] = row
            if results:
                results.add(row)

        if client is None:
            _sweep_rows(text, source, base_dir, bundle[3], todo, int(jobs), "", add)
        elif todo:
            _dask_rows(client, bundle, todo, batch_size, add)
        if sorted(rows) != todo:
            raise Error(f"{source}: the cluster returned the variants incomplete")
        if results:
            results.finish()
    finally:
        if results:
            results.close()
    return [_row_dict(info, r) for r in kept] + [_row_dict(info, rows[i]) for i in todo]
