"""The security-gap figure (coded.py) from a small report made by the uavsec binary
in this run (`security-gap --mcs 4 --blocklength 128`, a coarse grid): the PNG is
drawn, the values it plots are the report's (the thresholds lie between the grid
points around their crossings), and a file that is not a report exits 2 naming it."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(ROOT / "analysis"))
sys.path.insert(0, str(HERE))
import coded  # noqa: E402
from test_figures import run  # noqa: E402


def draw(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "analysis" / "coded.py"), *args],
                          capture_output=True, text=True)


def test_security_gap_figure(tmp_path):
    rep = tmp_path / "gap.json"
    run("security-gap", "--blocklength", "128", "--mcs", "4", "--random-bits", "24", "--sinr-db", "-24:8:2",
        "--max-packets", "200", "--max-block-errors", "50", "--output", str(rep))
    g = coded.load_report(str(rep))
    x = [p["sinr_db"] for p in g["points"]]
    bler = [p["bler"] for p in g["points"]]
    ber = [p["ber"] for p in g["points"]]
    rel, sec = g["reliability_threshold_db"], g["security_threshold_db"]
    assert rel is not None and sec is not None, g
    # The reliability threshold lies between the last point above eps and the first at or below.
    j = next(i for i, b in enumerate(bler) if b <= g["settings"]["epsilon"])
    assert x[j - 1] <= rel <= x[j]
    k = next(i for i, b in enumerate(ber) if b < 0.5 - g["settings"]["delta_s"])
    assert x[k - 1] <= sec <= x[k]
    assert abs(g["security_gap_db"] - (rel - sec)) < 1e-12
    r = draw(str(rep), "--out", str(tmp_path / "f"))
    assert r.returncode == 0, r.stderr
    png = tmp_path / "f" / coded.NAME
    assert png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_not_a_report_exits_2_naming_the_file(tmp_path):
    bad = tmp_path / "other.json"
    bad.write_text(json.dumps({"schemes": []}))
    r = draw(str(bad), "--out", str(tmp_path / "f"))
    assert r.returncode == 2 and str(bad) in r.stderr and "points" in r.stderr
    assert not (tmp_path / "f" / coded.NAME).exists()
    bad.write_text("{not json")
    r = draw(str(bad), "--out", str(tmp_path / "f"))
    assert r.returncode == 2 and str(bad) in r.stderr
