"""fulcrum.view(run_dir, out_html): the replay page of a run, as `fulcrum view` writes it (docs/viewer.md)."""
import json
import os
import subprocess
import warnings

import pytest

import fulcrum
from conftest import SOURCE_DIR

SCENARIO = SOURCE_DIR / "scenarios" / "pendulum_moving_floor_1dof.yaml"
THREE = SOURCE_DIR / "viewer" / "node_modules" / "three" / "build" / "three.core.js"


def page_data(path):
    html = open(path, encoding="utf-8").read()
    start = '<script type="application/json" id="fulcrum-data">'
    i = html.index(start) + len(start)
    return json.loads(html[i:html.index("</script>", i)].replace("<\\/", "</")), html


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    if not THREE.exists():
        if os.environ.get("CI") == "true":
            pytest.fail(f"{THREE} is missing (npm ci in viewer/); CI=true: the test must run")
        pytest.skip(f"{THREE} is missing (run npm ci in viewer/)")
    d = tmp_path_factory.mktemp("view") / "run"
    fulcrum.run_scenario(SCENARIO, d, duration=0.5)
    return d


def test_view_writes_the_page_the_cli_writes(run_dir, cli):
    out = run_dir / "py.html"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        path = fulcrum.view(run_dir, out)
    assert path == str(out)
    py, html = page_data(out)
    # The page's libraries are inlined from the viewer folder found beside the
    # library (no FULCRUM_VIEWER_DIR in the tests' environment).
    assert html.count("data-module=") == 7
    subprocess.run([cli, "view", str(run_dir), "--out", str(run_dir / "cli.html"), "--quiet"], check=True)
    c, _ = page_data(run_dir / "cli.html")
    # 0.5 s at 60 fps: frames t0 + k/60 for k = 0..30.
    assert py["frames"] == c["frames"] == 31
    for key in ("frame_t", "frame_record", "link_pose", "ground", "sole_pose", "force", "com", "zmp", "plots", "links",
                "summary", "contact"):
        assert py[key] == c[key], key
    # Both replay the run for the contact points' statuses: no estimate, no warning.
    assert not any("estimated" in str(w.message) for w in caught), [str(w.message) for w in caught]


def test_view_without_replay_estimates_the_statuses(run_dir):
    out = run_dir / "estimated.html"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fulcrum.view(run_dir, out, replay=False)
    assert any("contact point statuses estimated from the logged counts (no replay of the run was asked for)"
               in str(w.message) for w in caught), [str(w.message) for w in caught]
    py, _ = page_data(out)
    assert py["frames"] == 31


def test_view_errors(run_dir, tmp_path):
    with pytest.raises(ValueError, match=r"--fps must be in \(0, 1000\], got 0"):
        fulcrum.view(run_dir, tmp_path / "x.html", fps=0)
    with pytest.raises(fulcrum.Error, match="nowhere: cannot open log: no such file or folder"):
        fulcrum.view(tmp_path / "nowhere", tmp_path / "x.html")
    with pytest.raises(fulcrum.Error, match="no signal 'nope'"):
        fulcrum.view(run_dir, tmp_path / "x.html", signals=["t", "nope"])
    assert not (tmp_path / "x.html").exists()
