"""Two Python threads on one Simulation: each call is serialised by the
simulation's lock, so the run ends cleanly and every state either thread sees
is one the other could have left (no torn state, no crash)."""
import subprocess
import sys
import textwrap

from conftest import SOURCE_DIR

KICK = SOURCE_DIR / "scenarios" / "humanoid_kick.yaml"
SECONDS = 3.0


def test_two_threads_stepping_and_restoring_one_simulation():
    # In a child process: a crash (the segmentation fault this guards
    # against) is then a failed assertion, not a dead test runner.
    script = textwrap.dedent(f"""
        import sys, threading, time
        import numpy as np
        import fulcrum

        s = fulcrum.Simulation({str(KICK)!r})
        s.step(10)
        x0 = s.get_state()
        h0 = s.state_hash
        s.step(50)
        x50, h50 = s.get_state(), s.state_hash
        s.set_state(x0)
        assert s.state_hash == h0
        s.step(50)
        assert s.state_hash == h50 and s.get_state().tobytes() == x50.tobytes()  # deterministic alone
        s.set_state(x0)

        stop = time.monotonic() + {SECONDS}
        errors, counts = [], {{"steps": 0, "reads": 0, "seen50": 0}}
        b0, b50 = x0.tobytes(), x50.tobytes()

        def stepper():
            try:
                while time.monotonic() < stop:
                    s.step(50)          # from x0: both threads only ever restore x0
                    s.set_state(x0)
                    counts["steps"] += 1
            except BaseException as e:
                errors.append(("stepper", repr(e)))

        def reader():
            try:
                while time.monotonic() < stop:
                    h = s.state_hash
                    if h not in (h0, h50):
                        errors.append(("reader", "hash " + h)); return
                    x = s.get_state()
                    b = x.tobytes()
                    if b != b0 and b != b50:
                        errors.append(("reader", "a state that is neither x0 nor x0 + 50 steps")); return
                    counts["seen50"] += b == b50
                    s.set_state(x0)
                    counts["reads"] += 1
            except BaseException as e:
                errors.append(("reader", repr(e)))

        threads = [threading.Thread(target=stepper), threading.Thread(target=reader)]
        for t in threads: t.start()
        for t in threads: t.join()
        assert not errors, errors
        assert counts["steps"] > 0 and counts["reads"] > 0, counts
        s.set_state(x0)
        s.step(50)
        assert s.state_hash == h50, (s.state_hash, h50)  # still deterministic afterwards
        print("steps", counts["steps"], "reads", counts["reads"], "saw x50", counts["seen50"])
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    print(r.stdout)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr[-3000:])
    assert "steps" in r.stdout
