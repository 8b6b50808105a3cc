"""Ctrl-C: a long simulate stops with KeyboardInterrupt within one second of
SIGINT (a subprocess, so the test's own process gets no signal)."""

import signal
import subprocess
import sys
import time

CHILD = r"""
import signal, sys, time, uavsec
# A child started from a background job of a non-interactive shell inherits
# SIGINT ignored, and Python then leaves it ignored: install its default handler.
signal.signal(signal.SIGINT, signal.default_int_handler)
sc = uavsec.Scenario.paper()
[s] = uavsec.solve(sc)
started = []
def progress(done, total):
    if done > 0 and not started:
        started.append(1)
        print("running", flush=True)
try:
    uavsec.simulate(sc, trials=1e8, schedules=[s], threads=2, progress=progress)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(0)
print("finished", flush=True)
sys.exit(1)
"""


def test_ctrl_c_stops_a_long_simulate_within_a_second():
    p = subprocess.Popen([sys.executable, "-c", CHILD], stdout=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "running"
        time.sleep(0.3)
        t0 = time.monotonic()
        p.send_signal(signal.SIGINT)
        line = p.stdout.readline().strip()
        elapsed = time.monotonic() - t0
        assert line == "interrupted"
        assert elapsed < 1.0, elapsed
        assert p.wait(timeout=10) == 0
    finally:
        if p.poll() is None:
            p.kill()
