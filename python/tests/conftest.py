"""Shared fixtures: the CLI binary the Python numbers are compared with."""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _cli_path() -> Path:
    env = os.environ.get("UAVSEC_BIN")
    if env:
        return Path(env)
    for p in (REPO / "target" / "release" / "uavsec", REPO / "target" / "debug" / "uavsec"):
        if p.exists():
            return p
    pytest.skip("no uavsec CLI binary: set UAVSEC_BIN or run cargo build")


@pytest.fixture(scope="session")
def cli():
    """Run the uavsec CLI; returns (exit status, stdout, stderr)."""
    path = _cli_path()

    def run(*args, check=True):
        p = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True, timeout=600)
        if check and p.returncode != 0:
            raise AssertionError(f"uavsec {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """Run the CLI with --json and parse its stdout."""

    def run(*args):
        _, out, _ = cli(*args, "--json", "--quiet") if args[0] in ("simulate", "validate") else cli(*args, "--json")
        return json.loads(out)

    return run
