#!/usr/bin/env python3
"""Regenerates every number of the README's "Coded packets (5G NR LDPC)" section
from the binary (docs/coded-sim.md, docs/security-gap.md).

Full mode (default; about 15 min on 2 cores):
  * Table 1 at n = 256 and 1024, every scheme: `simulate --code nr-ldpc
    --blocklength N --scheme all --code-backoff-search --json` on Table 1 with
    simulation.coherence_symbols = 256 (so the joint Eve's packets span whole
    blocks; under LoS only her G2G gain is redrawn per block) and
    coding.max_packets = FULL_PACKETS: ast beside ast_coded, the MCS mix, Bob's
    mean BLER, Eve's and the joint Eve's mean BER on the secret bits (each
    with a 95 % interval from the per-slot binomial / packet counts), the
    smallest backoff on the 0.25 dB grid meeting eps;
  * the security gap of JTDORA's typical slot at n = 256 (`security-gap
    --from-slot`), written to docs/figures/security_gap.json (the figure's
    input, analysis/coded.py) and summarised.
  It prints the Markdown table lines and the gap sentence; `--check` fails
  unless each is in README.md as printed.

`--fast --check` (CI, < 3 min): JTDORA at n = 256 with FAST_PACKETS packets
per slot, no backoff search: its deterministic cells (ast, silent slots, MCS
mix) must equal the README's row exactly, its Monte-Carlo cells (ast_coded,
Bob's BLER, both Eves' BER) must agree with the README's within |z| < 5 (with
fewer packets than the full run the fast run's batches are a prefix of the
full run's, so the difference's variance is at most the fast run's; using
the sum of both is conservative);
and the security-gap curve at three grid points (BLER nearest 0.5 and 0.1,
and the point nearest the security threshold) at FAST_GAP_PACKETS packets
with their own streams, each BLER and BER within |z| < 5 of the committed
docs/figures/security_gap.json, whose thresholds must be the README's.
At most 10 z-checks at |z| < 5: false alarm <= 10 x 5.7e-7 = 5.7e-6 (normal
approximation of the counts). With FAST_PACKETS equal to the full run's 100
the JTDORA row is the full run's own (same streams): equal, z = 0.
"""
from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = os.environ.get("UAVSEC_BIN") or os.environ.get("UAVSEC") or str(ROOT / "target/debug/uavsec")
GAP_JSON = ROOT / "docs/figures/security_gap.json"
NS = (256, 1024)
SCHEMES = ("JTDORA", "ANOPC", "ANTD", "ANERA", "TDPC")
FULL_PACKETS = {256: 100, 1024: 100}
SEARCH_PACKETS = 100
FAST_PACKETS = 100
STEP_DB = 0.25
MAX_STEPS = 120
GAP_GRID = "-10:12:0.25"
GAP_PACKETS = 10000
GAP_ERRORS = 200
FAST_GAP_PACKETS = 300
Z = 5.0


def run(*args: str) -> dict:
    r = subprocess.run([BIN, *args], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"readme_coded.py: {' '.join(args)}: exit {r.returncode}\n{r.stderr}")
    return json.loads(r.stdout)


def scenario(tmp: str, packets: int) -> str:
    """Table 1 with coherence_symbols = 256 and coding.max_packets = packets."""
    text = (ROOT / "scenarios/paper.toml").read_text()
    text, k = re.subn(r"(?m)^coherence_symbols = \d+", "coherence_symbols = 256", text)
    if k != 1:
        sys.exit("readme_coded.py: scenarios/paper.toml has no coherence_symbols line")
    path = Path(tmp) / f"coded_{packets}.toml"
    if path.exists():
        return str(path)
    path.write_text(text + f"\n[coding]\nmax_packets = {packets}\n")
    return str(path)


def slot_stats(rep: dict) -> dict:
    """Per-scheme means over the sending slots and their standard errors: BLER
    from each slot's binomial count, BER from its packets (each secret bit's
    error indicator bounded: var <= p (1 - p) per bit, at most S bits per
    packet fully dependent, so var of a slot's BER <= p (1 - p) / packets)."""
    send = [s for s in rep["per_slot"] if s["bler_bob"] is not None]
    out = {"m": len(send)}
    for key in ("bler_bob", "ber_eve", "ber_joint_eve", "ber_bob"):
        vals = [s[key] for s in send if s[key] is not None]
        if not vals:
            out[key] = (None, None)
            continue
        var = sum(v * (1 - v) / s["packets"] for v, s in zip(vals, send)) / len(vals) ** 2
        out[key] = (sum(vals) / len(vals), math.sqrt(var))
    n = None
    tp = 0.0
    for s in rep["per_slot"]:
        if s["bler_bob"] is None:
            continue
        n = s["coded_bits"] / s["qm"]
        b = s["bler_bob"]
        tp += (0.5 * s["secret_bits"] / n) ** 2 * b * (1 - b) / s["packets"]
    slots = len(rep["per_slot"])
    out["ast_coded"] = (rep["ast_coded"], math.sqrt(tp) / slots)
    return out


def pm(v, se) -> str:
    if v is None:
        return "-"
    return f"{v:.4f} +- {1.96 * se:.4f}" if v >= 1e-3 else f"{v:.2e} +- {1.96 * se:.1e}"


def mix(rep: dict) -> str:
    return " ".join(f"{k}:{v}" for k, v in sorted(rep["mcs_mix"].items(), key=lambda kv: int(kv[0])))


def table_row(n: int, name: str, rep: dict) -> str:
    st = slot_stats(rep)
    b = rep.get("search")
    if b is None:
        b = "not searched yet"
    elif b["backoff_db"] is None:
        b = "none <= 30 dB"
    else:
        bl = "no slot sends" if b["bler_bob"] is None else f"{b['errors']} errors / {b['packets']} packets"
        b = f"{b['backoff_db']:g} dB ({bl})"
    silent = f"{rep['silent_slots']}/{len(rep['per_slot'])}"
    return (f"| {n} | {name} | {rep['ast_fbl']:.4f} | {pm(*st['ast_coded'])} | {silent} | {mix(rep)} | "
            f"{pm(*st['bler_bob'])} | {pm(*st['ber_eve'])} | {pm(*st['ber_joint_eve'])} | {b} |")


HEADER = ("| n | scheme | ast (normal approx.) | ast_coded | silent | MCS mix (index:slots) | BLER Bob | "
          "BER Eve (secret bits) | BER joint Eve (secret bits) | backoff meeting eps |\n"
          "|---|---|---|---|---|---|---|---|---|---|")


def coded_run(sc: str, n: int, schemes: str, *extra: str) -> dict:
    args = [sc, "--code", "nr-ldpc", "--blocklength", str(n), "--scheme", schemes, "--trials", "1e3",
            "--quiet", "--json", "--per-slot", *extra]
    v = run("simulate", *args)
    return {s["name"]: s["coded"] for s in v["schemes"]}


def backoff_search(sc: str, n: int, name: str, schedule: str) -> dict:
    """The smallest backoff k * 0.25 dB (k <= 120) with Bob's mean BLER over the
    sending slots <= eps (vacuously when no slot sends), as `simulate
    --code-backoff-search` defines it, found by doubling then bisection on k:
    each run at a given backoff is the same deterministic run the linear
    search makes (same streams), so the two agree wherever the criterion is
    monotone in k between 0 and the answer (a lower backoff never has a lower
    mean BLER). Bob-only cost: `--eve baseline` (the Eves draw nothing that
    Bob's packets use: the channel draws are the same with any Eve)."""
    cache = {}

    def ok(k: int) -> bool:
        if k not in cache:
            r = coded_run(sc, n, name, "--eve", "baseline", "--schedule", schedule, "--code-backoff-db",
                          f"{k * STEP_DB:g}")[name]
            eps = 1e-3
            send = [s for s in r["per_slot"] if s["bler_bob"] is not None]
            cache[k] = (r["bler_bob"] is None or r["bler_bob"] <= eps, r, send)
        return cache[k][0]

    lo, hi = -1, None
    k = 0
    while k <= MAX_STEPS:
        if ok(k):
            hi = k
            break
        lo = k
        k = 4 if k == 0 else min(2 * k, MAX_STEPS) if k < MAX_STEPS else MAX_STEPS + 1
    if hi is None:
        return {"backoff_db": None}
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if ok(mid):
            hi = mid
        else:
            lo = mid
    _, r, send = cache[hi]
    return {"backoff_db": hi * STEP_DB, "bler_bob": r["bler_bob"],
            "errors": sum(s["bob_block_errors"] for s in send), "packets": sum(s["packets"] for s in send),
            "runs": len(cache)}


def gap_sentence(g: dict) -> str:
    c = g["settings"]["code"]
    f = lambda x: "-" if x is None else f"{x:.2f}"  # noqa: E731
    rb, sb = g["reliability_threshold_bounds_db"], g["security_threshold_bounds_db"]

    def band(b):
        v = sorted(x for x in b if x is not None)
        return f"[{f(v[0])}, {f(v[-1])}]" if len(v) == 2 else "[not bracketed]"
    return (f"Security gap (n = {c['blocklength']}, MCS {c['mcs_index']}, K = {c['info_bits']}, "
            f"S = {c['secret_bits']}, slot {g['typical_slot']}): reliability threshold "
            f"{f(g['reliability_threshold_db'])} dB {band(rb)}, security threshold "
            f"{f(g['security_threshold_db'])} dB {band(sb)}, gap {f(g['security_gap_db'])} dB.")


def readme_lines() -> list[str]:
    return (ROOT / "README.md").read_text().splitlines()


def parse_pm(cell: str):
    m = re.fullmatch(r"\s*([0-9.e+-]+) \+- ([0-9.e+-]+)\s*", cell)
    return (float(m.group(1)), float(m.group(2)) / 1.96) if m else (None, None)


def zcheck(what: str, got, ref, fails: list, checks: list):
    (a, sa), (b, sb) = got, ref
    if a is None or b is None:
        if (a is None) != (b is None):
            fails.append(f"{what}: {a} vs README {b}")
        return
    se = math.hypot(sa, sb)
    z = 0.0 if se == 0 and a == b else (a - b) / se if se > 0 else math.inf
    checks.append((what, z))
    if abs(z) >= Z:
        fails.append(f"{what}: {a:.4g} vs README {b:.4g}, z = {z:.2f}")


def fast(check: bool) -> int:
    fails, checks = [], []
    with tempfile.TemporaryDirectory() as tmp:
        rep = coded_run(scenario(tmp, FAST_PACKETS), 256, "JTDORA")["JTDORA"]
    row = table_row(256, "JTDORA", rep)
    print(row)
    lines = [ln for ln in readme_lines() if ln.startswith("| 256 | JTDORA |")]
    if check and len(lines) != 1:
        fails.append("README.md has no (or several) '| 256 | JTDORA |' rows")
    if lines:
        ours, theirs = row.split("|"), lines[0].split("|")
        for k, name in ((3, "ast"), (5, "silent"), (6, "MCS mix")):  # deterministic
            if ours[k].strip() != theirs[k].strip():
                fails.append(f"{name}: {ours[k].strip()} vs README {theirs[k].strip()}")
        for k, name in ((4, "ast_coded"), (7, "BLER Bob"), (8, "BER Eve"), (9, "BER joint Eve")):
            zcheck(name, parse_pm(ours[k]), parse_pm(theirs[k]), fails, checks)
    ref = json.loads(GAP_JSON.read_text())
    pts = ref["points"]
    xs = [p["sinr_db"] for p in pts]
    # Three points with large counts: the one nearest the security threshold,
    # and the waterfall's points with BLER nearest 0.5 and 0.1 (near the
    # reliability threshold itself the counts are too small for |z|).
    near = lambda f: min(range(len(xs)), key=f)  # noqa: E731
    want = [near(lambda i: abs(pts[i]["bler"] - b)) for b in (0.5, 0.1)]
    if ref["security_threshold_db"] is not None:
        want.append(near(lambda i: abs(xs[i] - ref["security_threshold_db"])))
    idx = sorted(set(want))
    grid = ",".join(f"{xs[i]:g}" for i in idx)
    # The grid's indices key the streams: the fast run has its own points, an
    # independent sample.
    g = run("security-gap", "--blocklength", "256", "--from-slot", "--sinr-db", grid, "--max-packets",
            str(FAST_GAP_PACKETS), "--max-block-errors", str(GAP_ERRORS), "--json")
    for p, i in zip(g["points"], idx):
        r = pts[i]
        for key, ci in (("bler", "bler_ci95"), ("ber", "ber_ci95")):
            se = lambda q: (q[ci][1] - q[ci][0]) / (2 * 1.96)  # noqa: E731
            zcheck(f"gap {key} at {r['sinr_db']} dB", (p[key], se(p)), (r[key], se(r)), fails, checks)
    sent = gap_sentence(ref)
    if check and sent not in readme_lines():
        fails.append(f"README.md lacks: {sent}")
    for what, z in checks:
        print(f"  {what}: z = {z:+.2f}")
    if fails:
        print("\n".join(fails), file=sys.stderr)
        return 1
    if check:
        print(f"README coded numbers (fast): {len(checks)} z-checks |z| < {Z:g}, exact cells equal")
    return 0


def table_part(work: Path, sched: str, n: int, search: bool) -> None:
    """The runs of the table at blocklength n into work/table_<n>.json: the
    main run, then (with `search`) each scheme's backoff search."""
    reps = coded_run(scenario(str(work), FULL_PACKETS[n]), n, ",".join(SCHEMES), "--schedule", sched)
    (work / f"table_{n}.json").write_text(json.dumps(reps))
    if not search:
        return
    search_sc = scenario(str(work), SEARCH_PACKETS)
    for name in SCHEMES:
        reps[name]["search"] = backoff_search(search_sc, n, name, sched)
        print(f"# {table_row(n, name, reps[name])}", file=sys.stderr, flush=True)
        (work / f"table_{n}.json").write_text(json.dumps(reps))


def gap_part(work: Path) -> None:
    run("security-gap", "--blocklength", "256", "--from-slot", "--sinr-db", GAP_GRID, "--max-packets",
        str(GAP_PACKETS), "--max-block-errors", str(GAP_ERRORS), "--json", "--output",
        str(work / "gap.json"))


def full(check: bool, work: Path, parts: list[str]) -> int:
    """The parts (table at n = 256 and 1024 with the backoff searches, the
    gap) side by side into `work`, then the lines from what `work` holds."""
    from concurrent.futures import ThreadPoolExecutor
    work.mkdir(parents=True, exist_ok=True)
    sched = work / "designs.h5"
    if parts and not sched.exists():
        subprocess.run([BIN, "solve", "--scheme", ",".join(SCHEMES), "--output", str(sched)], check=True,
                       capture_output=True)
    for n in NS:  # the scenario files, written before the parts start
        scenario(str(work), FULL_PACKETS[n])
    scenario(str(work), SEARCH_PACKETS)
    jobs = {f"table{n}": (table_part, (work, str(sched), n, True)) for n in NS}
    jobs.update({f"main{n}": (table_part, (work, str(sched), n, False)) for n in NS})
    jobs["gap"] = (gap_part, (work,))
    with ThreadPoolExecutor(max(1, len(parts))) as ex:
        for f in [ex.submit(jobs[p][0], *jobs[p][1]) for p in parts]:
            f.result()
    out = HEADER.splitlines()
    for n in NS:
        t = work / f"table_{n}.json"
        if not t.exists():
            out.append(f"| {n} | (not run) |")
            continue
        reps = json.loads(t.read_text())
        out += [table_row(n, name, reps[name]) for name in SCHEMES]
    g = json.loads((work / "gap.json").read_text()) if (work / "gap.json").exists() else None
    if g is not None:
        GAP_JSON.write_text((work / "gap.json").read_text())
        out += ["", gap_sentence(g)]
    print("\n".join(out))
    if check:
        have = set(readme_lines())
        miss = [ln for ln in out if ln and ln not in have]
        if miss:
            print("README.md lacks:\n" + "\n".join(miss), file=sys.stderr)
            return 1
        print("README coded numbers: up to date")
    return 0


def main(argv: list[str]) -> int:
    import argparse
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fast", action="store_true", help="the CI check (needs --check to compare)")
    ap.add_argument("--check", action="store_true", help="compare with README.md")
    ap.add_argument("--workdir", help="keep the runs' JSON here (default: a temporary directory)")
    ap.add_argument("--parts", default="table256,table1024,gap",
                    help="comma list of table256, table1024 (main run + backoff searches), main256, "
                         "main1024 (main run only), gap; empty: only assemble --workdir")
    a = ap.parse_args(argv)
    if a.fast:
        return fast(a.check)
    parts = [p for p in a.parts.split(",") if p]
    if a.workdir:
        return full(a.check, Path(a.workdir), parts)
    with tempfile.TemporaryDirectory() as tmp:
        return full(a.check, Path(tmp), parts)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
