#!/usr/bin/env python3
"""Regenerate the README's numbers from the uavsec binary and check them.

    scripts/readme_numbers.py --fast   # CI: every closed-form number exactly (as printed),
                                       # Monte-Carlo claims at small trial counts within |z| < 5
    scripts/readme_numbers.py --full   # also the Monte-Carlo numbers at the README's trial
                                       # counts, exactly as printed (same seed = same bits)
    scripts/readme_numbers.py --full --print   # print every regenerated number (to update the README)

The binary is $UAVSEC_BIN, else target/release/uavsec, else target/debug/uavsec.
Each claim names the command that produces it. A number is "as printed" when the
regenerated value, rounded to the README's digits, is the README's string. Exit
0 when every claim holds, 1 naming every claim that does not, 2 on usage errors.

Statistical checks of the fast mode: a Monte-Carlo estimate at small trials
against the README's analytic value, |z| < 5 with the run's own standard error;
there are at most 10 such checks, so a correct README fails by chance with
probability <= 10 x 5.7e-7 = 5.7e-6 (normal z; the batch means are sums of
thousands of terms). --full reads sweep files with h5py (run it with a Python that has
analysis/requirements.txt); the fast mode is stdlib only. The checks beyond the tables are in
scripts/readme_numbers_more.py.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCHEMES = ["JTDORA", "ANOPC", "ANTD", "ANERA", "TDPC"]


def binary() -> str:
    for b in [os.environ.get("UAVSEC_BIN"), ROOT / "target/release/uavsec", ROOT / "target/debug/uavsec"]:
        if b and Path(b).is_file():
            return str(b)
    sys.exit("readme_numbers: no uavsec binary (build it, or set UAVSEC_BIN)")


class Checker:
    def __init__(self, readme: str, bin_: str, show: bool):
        self.readme, self.bin, self.show = readme, bin_, show
        self.failures: list[str] = []
        self.checked = 0

    def run_json(self, *args: str) -> dict:
        p = subprocess.run([self.bin, *args, "--json"], capture_output=True, text=True)
        if p.returncode != 0:
            raise SystemExit(f"readme_numbers: `uavsec {' '.join(args)} --json` exited {p.returncode}: {p.stderr}")
        return json.loads(p.stdout)

    def run(self, *args: str) -> None:
        p = subprocess.run([self.bin, *args], capture_output=True, text=True)
        if p.returncode != 0:
            raise SystemExit(f"readme_numbers: `uavsec {' '.join(args)}` exited {p.returncode}: {p.stderr}")

    def printed(self, what: str, readme_text: str, value: float, cmd: str) -> None:
        """`readme_text` (a number as the README prints it) equals `value` rounded to its digits."""
        self.checked += 1
        digits = len(readme_text.split(".")[1]) if "." in readme_text else 0
        got = f"{value:.{digits}f}"
        if got == "-0" + ("." + "0" * digits if digits else ""):
            got = got[1:]
        if self.show:
            print(f"{what}: {got} (README {readme_text}; {cmd})")
        if got != readme_text.lstrip("+"):
            self.failures.append(f"{what}: README says {readme_text}, `{cmd}` gives {got}")

    def within(self, what: str, readme_value: float, est: float, se: float, cmd: str) -> None:
        """A Monte-Carlo estimate agrees with the README's value: |z| < 5."""
        self.checked += 1
        z = (est - readme_value) / se if se > 0 else float("inf")
        if self.show:
            print(f"{what}: {est:.5f} +- {se:.5f} (z = {z:+.2f} against README {readme_value}; {cmd})")
        if not abs(z) < 5:
            self.failures.append(f"{what}: `{cmd}` gives {est} +- {se}, z = {z:.2f} against the README's {readme_value}")

    def phrase(self, pattern: str) -> re.Match:
        m = re.search(pattern, self.readme, re.S)
        if m is None:
            self.failures.append(f"README text not found: /{pattern}/ (reworded? update scripts/readme_numbers.py)")
        return m

    def table(self, header: str) -> list[list[str]]:
        """The rows (cells as strings) of the Markdown table whose header line starts with `header`."""
        lines = self.readme.splitlines()
        for i, line in enumerate(lines):
            if line.startswith(header):
                rows = []
                for row in lines[i + 2:]:
                    if not row.startswith("|"):
                        break
                    rows.append([c.strip() for c in row.strip().strip("|").split("|")])
                return rows
        self.failures.append(f"README table not found: {header}")
        return []


def asr_of(doc: dict) -> dict[str, dict]:
    return {s["name"]: s for s in doc["schemes"]}


def check_results_tables(c: Checker) -> None:
    """Results on Table 1: ASR against T and against (P_ave, lambda), every scheme."""
    for row in c.table("| T (s) | JTDORA | ANOPC"):
        t = row[0]
        cmd = f"solve --scheme all --duration-s {t}"
        s = asr_of(c.run_json("solve", "--scheme", "all", "--duration-s", t))
        for name, cell in zip(SCHEMES, row[1:]):
            c.printed(f"T = {t} s, {name}", cell, s[name]["asr"], cmd)
            if s[name]["stop_reason"] not in ("converged", "fixed") or s[name]["trajectory_failures"]:
                c.failures.append(f"{cmd}: {name} stopped with {s[name]['stop_reason']}")
    for row in c.table("| P_ave (dBm) | lambda"):
        p, lam = row[0], row[1]
        cmd = f"solve --scheme all --duration-s 120 --p-ave-dbm {p} --lambda {lam}"
        s = asr_of(c.run_json("solve", "--scheme", "all", "--duration-s", "120", f"--p-ave-dbm={p}", "--lambda", lam))
        for name, cell in zip(SCHEMES, row[2:]):
            c.printed(f"P_ave = {p} dBm, lambda = {lam}, {name}", cell, s[name]["asr"], cmd)


def check_robust_tables(c: Checker) -> None:
    """Robust design: worst-case and nominal ASR of JTDORA and RJTDORA against r and against T."""
    def rows(header: str, args_of):
        for row in c.table(header):
            args = args_of(row[0])
            cmd = "solve --scheme JTDORA,RJTDORA " + " ".join(args)
            s = asr_of(c.run_json("solve", "--scheme", "JTDORA,RJTDORA", *args))
            j, r = s["JTDORA"], s["RJTDORA"]
            jw = j.get("asr_worst_case", j["asr"])
            rw = r.get("asr_worst_case", r["asr"])
            jn, rn = j.get("asr_ideal", j["asr"]), r.get("asr_ideal", r["asr"])
            c.printed(f"{row[0]}: JTDORA worst case", row[1], jw, cmd)
            c.printed(f"{row[0]}: RJTDORA worst case", row[2], rw, cmd)
            c.printed(f"{row[0]}: gain %", row[3].split()[0], 100 * (rw / jw - 1), cmd)
            c.printed(f"{row[0]}: JTDORA nominal", row[4], jn, cmd)
            c.printed(f"{row[0]}: RJTDORA nominal", row[5].split()[0], rn, cmd)
            m = re.search(r"\(([-+0-9.]+) %\)", row[5])
            if m and m.group(1) != "0":
                c.printed(f"{row[0]}: nominal given up %", m.group(1), 100 * (rn / jn - 1), cmd)

    rows("| r (m) | JTDORA worst case", lambda r: ["--eve-uncertainty-m", r])
    rows("| T (s) | JTDORA worst case", lambda t: ["--eve-uncertainty-m", "25", "--duration-s", t])


def check_relaxed(c: Checker) -> None:
    """Relaxed assumptions: residual AN, Rician K and the LS coherence block (closed forms)."""
    def ana(*args: str) -> dict[str, float]:
        doc = c.run_json("simulate", "--trials", "150", "--batches", "50", "--quiet", *args)
        return {s["name"]: s["asr_analytic"] for s in doc["schemes"]}

    # Imperfect AN cancellation.
    m = c.phrase(r"Down to\s+-30 dB nothing changes visibly \(JTDORA ([0-9.]+) -> ([0-9.]+) bit/s/Hz\)")
    if m:
        c.printed("residual -30 dB: JTDORA", m.group(2), ana("--scheme", "JTDORA", "--an-residual-db=-30")["JTDORA"],
                  "simulate --an-residual-db -30 (asr_analytic)")
    m = c.phrase(r"at -20 dB\s+JTDORA loses ([0-9.]+) \(([0-9.]+) %\)")
    if m:
        a = ana("--scheme", "JTDORA", "--an-residual-db=-20")["JTDORA"]
        c.printed("residual -20 dB: JTDORA loss", m.group(1), _ideal(c) - a,
                  "simulate --an-residual-db -20")
    m = c.phrase(r"at -10 dB JTDORA\s+has ([0-9.]+), at 0 dB ([0-9]+\.[0-9]+)")
    if m:
        c.printed("residual -10 dB: JTDORA", m.group(1), ana("--scheme", "JTDORA", "--an-residual-db=-10")["JTDORA"],
                  "simulate --an-residual-db -10")
        c.printed("residual 0 dB: JTDORA", m.group(2), ana("--scheme", "JTDORA", "--an-residual-db=0")["JTDORA"],
                  "simulate --an-residual-db 0")
    m = c.phrase(r"\*\*JTDORA falls below TDPC at a residual of (-[0-9.]+) dB\*\*")
    if m:
        grid = [-20 + k for k in range(21)]
        vals = [ana("--scheme", "JTDORA,TDPC", f"--an-residual-db={r}") for r in grid]
        d = [v["JTDORA"] - v["TDPC"] for v in vals]
        cross = next((grid[k] + d[k] / (d[k] - d[k + 1]) for k in range(len(d) - 1) if d[k] > 0 >= d[k + 1]),
                     float("nan"))
        c.printed("residual crossing JTDORA = TDPC (dB)", m.group(1), cross, "simulate --an-residual-db -20..0")
    # Rician fading.
    m = c.phrase(r"At K = 6 dB JTDORA drops from ([0-9.]+) to ([0-9.]+) bit/s/Hz \(-([0-9.]+) %\)\s+"
                 r"and TDPC from ([0-9.]+) to ([0-9.]+) \(-([0-9.]+) %\)")
    if m:
        v = ana("--scheme", "JTDORA,TDPC", "--rician-k-db", "6")
        c.printed("K = 6 dB: JTDORA", m.group(2), v["JTDORA"], "simulate --rician-k-db 6")
        c.printed("K = 6 dB: TDPC", m.group(5), v["TDPC"], "simulate --rician-k-db 6")
    m = c.phrase(r"at K = 0 dB, Rayleigh-like, JTDORA ([0-9.]+) against TDPC ([0-9.]+)")
    if m:
        v = ana("--scheme", "JTDORA,TDPC", "--rician-k-db", "0")
        c.printed("K = 0 dB: JTDORA", m.group(1), v["JTDORA"], "simulate --rician-k-db 0")
        c.printed("K = 0 dB: TDPC", m.group(2), v["TDPC"], "simulate --rician-k-db 0")
    # LS-estimated cancellation (whole blocks: the analytic value is (I6) at L).
    m = c.phrase(r"JTDORA keeps ([0-9.]+) at L = 10, ([0-9.]+) at L = 50, ([0-9.]+) at L = 100 \(-([0-9.]+) %\) and\s+"
                 r"([0-9.]+) at L = 1000")
    if m:
        with tempfile.TemporaryDirectory() as d:
            for grp, l in [(1, 10), (2, 50), (3, 100), (5, 1000)]:
                sc = Path(d) / f"ls{l}.toml"
                sc.write_text(f'[simulation]\ncoherence_symbols = {l}\n[bob]\nan_cancellation = "estimated"\n')
                doc = c.run_json("simulate", str(sc), "--scheme", "JTDORA", "--trials", str(50 * l),
                                 "--batches", "50", "--quiet")
                c.printed(f"LS L = {l}: JTDORA", m.group(grp), doc["schemes"][0]["asr_analytic"],
                          f"simulate ls.toml (L = {l}) --trials {50 * l} (asr_analytic)")


_IDEAL = {}


def _ideal(c: Checker) -> float:
    if "v" not in _IDEAL:
        _IDEAL["v"] = asr_of(c.run_json("solve", "--scheme", "JTDORA"))["JTDORA"]["asr"]
    return _IDEAL["v"]


def check_montecarlo(c: Checker, full: bool) -> None:
    """The Monte-Carlo paragraph on Table 1: JTDORA's D analytic and simulated."""
    m = c.phrase(r"JTDORA D = ([0-9.]+) analytic, ([0-9.]+) \+- ([0-9.]+) simulated\s+\(95 % CI, z = ([-0-9.]+)\)")
    if not m:
        return
    trials = "1e5" if full else "2e3"
    cmd = f"simulate --trials {trials} --scheme JTDORA"
    s = c.run_json("simulate", "--trials", trials, "--scheme", "JTDORA", "--quiet")["schemes"][0]
    c.printed("JTDORA D analytic", m.group(1), s["asr_signed_analytic"], cmd)
    if full:
        c.printed("JTDORA D simulated", m.group(2), s["asr_signed_empirical"], cmd)
        c.printed("JTDORA D 95 % CI", m.group(3), 1.96 * s["asr_empirical_stderr"], cmd)
        c.printed("JTDORA D z", m.group(4), s["asr_z"], cmd)
        mz = c.phrase(r"every slot's \|z\| below ([0-9.]+);")
        if mz:
            c.checked += 1
            if not s["max_abs_z"] < float(mz.group(1)):
                c.failures.append(f"{cmd}: worst slot |z| {s['max_abs_z']:.2f}, README: below {mz.group(1)}")
    else:
        c.within("JTDORA D simulated (small trials)", float(m.group(1)), s["asr_signed_empirical"],
                 s["asr_empirical_stderr"], cmd)
    m = c.phrase(r"The joint Eve costs JTDORA ([0-9.]+)\s+bit/s/Hz \(([0-9.]+) -> ([0-9.]+) analytic, ([0-9.]+) simulated")
    if m:
        c.printed("joint Eve: JTDORA analytic", m.group(3), s["asr_joint_eve_analytic"], cmd)
        c.printed("joint Eve: cost", m.group(1), s["asr_analytic"] - s["asr_joint_eve_analytic"], cmd)
        if full:
            c.printed("joint Eve: JTDORA simulated", m.group(4), s["asr_joint_eve_signed_empirical"], cmd)
        else:
            c.within("joint Eve: JTDORA simulated (small trials)", float(m.group(3)),
                     s["asr_joint_eve_signed_empirical"], s["asr_joint_eve_stderr"], cmd)


def check_baseline_facts(c: Checker) -> None:
    """T_min and the detour of the T = 100 s paragraph (closed forms)."""
    m = c.phrase(r"T_min = 400 N / \(\(N \+ 1\) V\) = ([0-9.]+) s")
    if m:
        c.printed("T_min", m.group(1), 400 * 100 / (101 * 4), "T_min = 400 N / ((N + 1) V)")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--fast", action="store_true", help="closed forms exactly, Monte Carlo at small trials")
    mode.add_argument("--full", action="store_true", help="also the Monte-Carlo numbers as printed")
    ap.add_argument("--print", dest="show", action="store_true", help="print every regenerated number")
    ap.add_argument("--readme", default=str(ROOT / "README.md"))
    a = ap.parse_args(argv)
    c = Checker(Path(a.readme).read_text(), binary(), a.show)
    check_baseline_facts(c)
    check_results_tables(c)
    check_robust_tables(c)
    check_relaxed(c)
    check_montecarlo(c, a.full)
    from readme_numbers_more import (check_captions, check_corrections, check_figure_runs_z,
                                     check_impairment_example, check_robust_extra, check_robust_sentences,
                                     check_secrecy_map, check_several_eves, check_trajectory_facts,
                                     check_validate_example)
    check_secrecy_map(c, a.full)
    check_robust_extra(c, a.full)
    check_captions(c, a.full)
    check_impairment_example(c, a.full)
    check_trajectory_facts(c)
    check_robust_sentences(c)
    check_several_eves(c)
    check_corrections(c)
    check_validate_example(c)
    if a.full:
        check_figure_runs_z(c)
    for f in c.failures:
        print(f"STALE: {f}", file=sys.stderr)
    print(f"readme_numbers ({'full' if a.full else 'fast'}): {c.checked} numbers checked, "
          f"{len(c.failures)} stale")
    return 1 if c.failures else 0


if __name__ == "__main__":
    sys.exit(main())
