"""figures.py on sweeps of any axes (issue 17 item 8): it draws what the file's axes
allow and skips the rest with a one-line note, never a traceback."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
BIN = os.environ.get("UAVSEC_BIN", str(ROOT / "target" / "release" / "uavsec"))
PNG = b"\x89PNG\r\n\x1a\n"

# (name, sweep arguments, PNGs that must be drawn, figures that must be skipped)
CASES = [
    # The reproducer: a 1-D sweep over T only.
    ("1d-duration", ["--duration-s", "100:140:20"],
     ["asr_vs_duration.png", "trajectories.png", "convergence.png"], ["asr_vs_power.png"]),
    ("1d-height", ["--axis", "geometry.height_m=80,100,120"],
     ["asr_vs_geometry_height_m.png", "trajectories.png", "convergence.png"],
     ["asr_vs_duration.png", "asr_vs_power.png"]),
    ("1d-power", ["--p-ave-dbm", "-5,0"],
     ["asr_vs_power.png", "trajectories.png", "convergence.png"], ["asr_vs_duration.png"]),
    ("2d-lambda-eta", ["--lambda", "0.5,0.9", "--axis", "channel.eta=3,3.5"],
     ["asr_vs_power_lambda.png", "asr_vs_channel_eta.png", "trajectories.png", "convergence.png"],
     ["asr_vs_duration.png", "asr_vs_power.png"]),
    ("2d-eve-xy", ["--axis", "geometry.eve_xy_m.x=50,100", "--axis", "geometry.eve_xy_m.y=-20,0"],
     ["asr_vs_geometry_eve_xy_m_x.png", "asr_vs_geometry_eve_xy_m_y.png", "trajectories.png"],
     ["asr_vs_duration.png", "asr_vs_power.png"]),
    ("3d-height-power-duration",
     ["--axis", "geometry.height_m=90,100", "--p-ave-dbm", "0,5", "--duration-s", "110,120"],
     ["asr_vs_duration.png", "asr_vs_power.png", "asr_vs_geometry_height_m.png", "trajectories.png",
      "convergence.png"], []),
]


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([BIN, *args], check=True, capture_output=True, text=True)


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("run")
    f = d / "run.h5"
    run("simulate", "--trials", "2000", "--slots", "10", "--scheme", "all", "--quiet", "--output", str(f))
    return f


@pytest.mark.parametrize("name,args,drawn,skipped", CASES, ids=[c[0] for c in CASES])
def test_figures_draw_what_the_axes_allow(name, args, drawn, skipped, run_file, tmp_path):
    sweep = tmp_path / f"{name}.h5"
    run("sweep", *args, "--slots", "10", "--quiet", "--output", str(sweep))
    out = tmp_path / "fig"
    p = subprocess.run([sys.executable, str(ROOT / "analysis" / "figures.py"), str(sweep), str(run_file),
                        "--out", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "Traceback" not in p.stderr
    for png in drawn:
        f = out / png
        assert f.exists(), (png, sorted(os.listdir(out)))
        assert f.read_bytes()[:8] == PNG
        assert str(f) in p.stdout.splitlines()
    notes = [line for line in p.stderr.splitlines() if "skipping" in line]
    for png in skipped:
        assert not (out / png).exists(), png
        # One line per skipped figure, naming the figure and the axis it needs.
        assert sum(png in line for line in notes) == 1, (png, p.stderr)
        assert any("needs the sweep axis" in line and png in line for line in notes)
    assert len(notes) == len(skipped), p.stderr
