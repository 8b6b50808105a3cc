"""The short-packet figures (fbl.py) from small files made by the uavsec binary in this
run (20 slots): AST vs n, AIL vs K, FJTDORA's schedule beside JTDORA's; with the values
they plot checked where the model fixes them (docs/fbl.md: in the design world Bob's
error is eps and the leakage delta; FJTDORA's AST >= JTDORA's; AST < ASR)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(ROOT / "analysis"))
sys.path.insert(0, str(HERE))
import fbl  # noqa: E402
from test_figures import run  # noqa: E402

SMALL = ["--slots", "20", "--quiet"]


def figures(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "analysis" / "figures.py"), *args],
                          capture_output=True, text=True)


def is_png(p: Path) -> bool:
    return p.stat().st_size > 10_000 and p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_ast_vs_blocklength_and_schedule(tmp_path):
    sw, sol = tmp_path / "ast_n.h5", tmp_path / "n100.h5"
    run("sweep", "--axis", "fbl.blocklength=100,1000,100000", "--scheme", "JTDORA,TDPC,FJTDORA", *SMALL,
        "--output", str(sw))
    run("solve", "--scheme", "JTDORA,FJTDORA", "--blocklength", "100", "--slots", "20", "--output", str(sol))
    with h5py.File(sw, "r") as f:
        g = f["sweep"]
        names = [s for s in g["scheme"].asstr()[()]]
        ast, asr = g["ast_ideal"][()], g["asr"][()]
        j, t, fj = names.index("JTDORA"), names.index("TDPC"), names.index("FJTDORA")
        assert np.all(ast[:, fj] >= ast[:, j]), ast
        assert np.all(ast < asr) and np.all(np.diff(ast[:, j]) > 0) and np.all(np.diff(ast[:, t]) > 0)
        # JTDORA's and TDPC's designs do not read n: one ASR per scheme at every n.
        assert np.all(asr[:, j] == asr[0, j]) and np.all(asr[:, t] == asr[0, t])
    with h5py.File(sol, "r") as f:
        for name in ("JTDORA", "FJTDORA"):
            a = f["schemes"][name]["fbl"].attrs
            assert abs(a["bler_bob"] - 1e-3) < 1e-12 and abs(a["ail"] - 1e-3) < 1e-12
    r = figures("--fbl-ast-n", str(sw), "--fbl-schedule", str(sol), "--out", str(tmp_path / "f"))
    assert r.returncode == 0, r.stderr
    assert is_png(tmp_path / "f" / "ast_vs_blocklength.png")
    assert is_png(tmp_path / "f" / "fjtdora_schedule.png")
    # A file of the wrong kind: exit 2 naming the file, no figure.
    r = figures("--fbl-ail-k", str(sw), "--out", str(tmp_path / "g"))
    assert r.returncode == 2 and str(sw) in r.stderr and "channel.rician_k_db" in r.stderr
    assert not (tmp_path / "g" / "ail_vs_rician_k.png").exists()


def test_ail_vs_rician(tmp_path):
    sw = tmp_path / "ail_k.h5"
    run("sweep", "--blocklength", "100", "--axis", "channel.rician_k_db=6,inf", "--scheme", "JTDORA,TDPC",
        "--slots", "10", "--quiet", "--output", str(sw))
    with h5py.File(sw, "r") as f:
        g = f["sweep"]
        k, ail, bler = g["channel.rician_k_db"][()], g["ail"][()], g["bler_bob"][()]
        los, fad = int(np.argmax(np.isinf(k))), int(np.argmax(np.isfinite(k)))
        # Without fading the simulated world is the design world: exactly the targets.
        assert np.all(np.abs(ail[los] - 1e-3) < 1e-12) and np.all(np.abs(bler[los] - 1e-3) < 1e-12)
        # K = 6 dB: the LoS designs leak more than delta and err more than eps.
        assert np.all(ail[fad] > 1e-2) and np.all(bler[fad] > 1e-2)
        assert fbl._fbl(f, "blocklength") == 100
    r = figures("--fbl-ail-k", str(sw), "--out", str(tmp_path / "f"))
    assert r.returncode == 0, r.stderr
    assert is_png(tmp_path / "f" / "ail_vs_rician_k.png")
