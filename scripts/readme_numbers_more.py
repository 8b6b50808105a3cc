"""The README numbers beyond the tables: secrecy map, robust Monte Carlo, figure captions,
trajectory facts, corrections, the validate example (used by scripts/readme_numbers.py)."""
from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

from readme_numbers import SCHEMES, Checker, asr_of


def _scenario(c: Checker, text: str) -> str:
    """A scenario file with `text` (TOML), kept until the run ends."""
    if not hasattr(c, "tmp"):
        c.tmp = tempfile.TemporaryDirectory()
    fd, p = tempfile.mkstemp(suffix=".toml", dir=c.tmp.name)  # unique also across the worker threads
    with os.fdopen(fd, "w") as f:
        f.write(text)
    return p


def _schedule_file(c: Checker) -> str:
    """Every scheme solved once on Table 1 (simulation-only settings reuse it)."""
    if not hasattr(c, "sched"):
        _scenario(c, "")
        c.sched = str(Path(c.tmp.name) / "table1.h5")
        c.run("solve", "--scheme", "all", "--output", c.sched)
    return c.sched


def _analytic_on_table1(c: Checker, *args: str) -> dict[str, dict]:
    """`simulate --schedule` of the Table-1 designs (every scheme) at tiny trials: the closed forms."""
    doc = c.run_json("simulate", "--schedule", _schedule_file(c), "--scheme", "all", "--trials", "150",
                     "--batches", "50", "--quiet", *args)
    return asr_of(doc)


def _pmap(f, xs):
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(2) as ex:
        return list(ex.map(f, xs))


def check_secrecy_map(c: Checker, full: bool) -> None:
    """Secrecy map: JTDORA - TDPC over Eve's position on the 41 x 41 grid of 10 m steps."""
    m = c.phrase(r"JTDORA - TDPC is positive \(AN pays, by up to ([0-9.]+) bit/s/Hz\) only where Eve\s+is close to Bob: "
                 r"at every grid point closer than ([0-9]+) m to him \(at \((-?[0-9]+), 0\), [0-9]+ m behind him, TDPC "
                 r"is\s+already ahead by ([0-9.]+)\), and on this grid nowhere beyond\s+([0-9.]+) m \(the farthest "
                 r"positive points, \+([0-9.]+) bit/s/Hz, are \(([0-9]+), \+-([0-9]+)\)\)")
    m2 = c.phrase(r"Farther out TDPC is better by up to\s+([0-9.]+) bit/s/Hz")
    if not m:
        return

    def diff(xy):
        sc = _scenario(c, f"[geometry]\neve_xy_m = [{xy[0]:.1f}, {xy[1]:.1f}]\n")
        s = asr_of(c.run_json("solve", sc, "--scheme", "JTDORA,TDPC"))
        return s["JTDORA"]["asr"] - s["TDPC"]["asr"]

    grid = [(10.0 * i, 10.0 * j) for i in range(-20, 21) for j in range(-20, 21) if (i, j) != (0, 0)]
    px, py = float(m.group(7)), float(m.group(8))
    cmd = "solve --scheme JTDORA,TDPC with geometry.eve_xy_m"
    for sy in (py, -py):
        c.printed(f"map: JTDORA - TDPC at ({px:g}, {sy:g})", m.group(6), diff((px, sy)), cmd)
    c.printed("map: distance of the farthest positive point", m.group(5), (px * px + py * py) ** 0.5, "hypot")
    bx = float(m.group(3))
    c.printed(f"map: TDPC - JTDORA at ({bx:g}, 0)", m.group(4), -diff((bx, 0.0)), cmd)
    r_in = float(m.group(2))
    # Fast: the grid points 80..90 m from Bob (nearest the boundary of the claim); full: every point.
    pts = grid if full else [p for p in grid if r_in - 10 < (p[0] ** 2 + p[1] ** 2) ** 0.5 < r_in]
    ds = dict(zip(pts, _pmap(diff, pts)))
    c.checked += 1
    neg = [p for p, d in ds.items() if (p[0] ** 2 + p[1] ** 2) ** 0.5 < r_in and not d > 0]
    if neg:
        c.failures.append(f"map: JTDORA - TDPC not positive closer than {r_in:g} m at {neg[:5]}")
    if full:
        pos = [p for p, d in ds.items() if d > 0]
        far = max(pos, key=lambda p: p[0] ** 2 + p[1] ** 2)
        c.printed("map: farthest positive point (m)", m.group(5), (far[0] ** 2 + far[1] ** 2) ** 0.5, "sweep 41 x 41")
        c.printed("map: JTDORA - TDPC largest", m.group(1), max(ds.values()), "sweep 41 x 41")
        if m2:
            c.printed("map: TDPC - JTDORA largest", m2.group(1), -min(ds.values()), "sweep 41 x 41")


def check_robust_extra(c: Checker, full: bool) -> None:
    """Robust design: the r = 1000 m disk, the figure's Monte Carlo, closest approach and mean alpha."""
    m = c.phrase(r"RJTDORA still converges \(worst case ([0-9.]+),")
    if m:
        s = asr_of(c.run_json("solve", "--scheme", "RJTDORA,RTDPC", "--eve-uncertainty-m", "1000"))
        c.printed("r = 1000 m: RJTDORA worst case", m.group(1), s["RJTDORA"].get("asr_worst_case", s["RJTDORA"]["asr"]),
                  "solve --scheme RJTDORA,RTDPC --eve-uncertainty-m 1000")
        c.checked += 1
        if s["RJTDORA"]["stop_reason"] != "converged" or not s["RTDPC"]["stop_reason"].startswith("degenerate"):
            c.failures.append(f"r = 1000 m: stops {s['RJTDORA']['stop_reason']}, {s['RTDPC']['stop_reason']} (README: converged, degenerate)")
    m = c.phrase(r"e\.g\.\s+([0-9.]+) \+- ([0-9.]+) against ([0-9.]+) at r = 25 m, z = ([-0-9.]+); the 12 z-scores of\s+"
                 r"the run lie within \+-([0-9.]+)\)")
    if m:
        trials = "1e5" if full else "2e3"
        wc = ["--eve-uncertainty-m", "25", "--eve-at-worst-point"]
        cmd = f"simulate --scheme RJTDORA --eve-uncertainty-m 25 --eve-at-worst-point --trials {trials}"
        s = c.run_json("simulate", "--scheme", "RJTDORA", *wc, "--trials", trials, "--quiet")["schemes"][0]
        c.printed("robust MC: RJTDORA worst-case ASR (r = 25 m)", m.group(3), s["asr_signed_analytic"], cmd)
        if full:
            _robust_mc_sweep(c, m)
        else:
            c.within("robust MC: RJTDORA simulated (small trials)", float(m.group(3)), s["asr_signed_empirical"],
                     s["asr_empirical_stderr"], cmd)
    m = c.phrase(r"Bob\s+\(([0-9.]+) m for JTDORA, ([0-9.]+) m at r = 25 m, ([0-9.]+) m at 50 m\), so nearer the\s+"
                 r"nominal Eve, and spends more on AN \(mean alpha ([0-9.]+) -> ([0-9.]+) -> ([0-9.]+)\)")
    if m:
        for k, (scheme, r) in enumerate([("JTDORA", "0"), ("RJTDORA", "25"), ("RJTDORA", "50")]):
            cmd = f"solve --scheme {scheme} --eve-uncertainty-m {r} --per-slot"
            sch = asr_of(c.run_json("solve", "--scheme", scheme, "--eve-uncertainty-m", r, "--per-slot"))[scheme]["schedule"]
            c.printed(f"{cmd}: closest approach to Bob (m)", m.group(1 + k),
                      min((x * x + y * y) ** 0.5 for x, y in zip(sch["x"], sch["y"])), cmd)
            c.printed(f"{cmd}: mean alpha", m.group(4 + k), sum(sch["alpha"]) / len(sch["alpha"]), cmd)


def _robust_mc_sweep(c: Checker, m: re.Match) -> None:
    """The figure's run (a 4-point sweep: its streams are keyed by the point's index, so it is not
    `simulate`'s run): RJTDORA at r = 25 m and the 12 z-scores. Reads the file with h5py."""
    cmd = ("sweep worst.toml --axis geometry.eve_uncertainty_m=0,10,25,50 --scheme JTDORA,RJTDORA,TDPC "
           "--trials 1e5")
    try:
        import h5py
    except ImportError:
        c.failures.append(f"robust MC: `{cmd}` needs h5py to read (run --full with target/analysis-venv/bin/python)")
        return
    worst = _scenario(c, "[geometry]\neve_at_worst_point = true\n")
    out = str(Path(c.tmp.name) / "robust_mc.h5")
    c.run("sweep", worst, "--axis", "geometry.eve_uncertainty_m=0,10,25,50", "--scheme", "JTDORA,RJTDORA,TDPC",
          "--trials", "1e5", "--quiet", "--output", out)
    with h5py.File(out, "r") as f:
        g = f["sweep"]
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in g["scheme"][()]]
        a, e, se = (g[k][()] for k in ("asr_signed_analytic", "asr_signed_empirical", "asr_signed_stderr"))
    k = names.index("RJTDORA")
    c.printed("robust MC: RJTDORA simulated (r = 25 m)", m.group(1), e[2, k], cmd)
    c.printed("robust MC: 95 % CI", m.group(2), 1.96 * se[2, k], cmd)
    c.printed("robust MC: z", m.group(4), (e[2, k] - a[2, k]) / se[2, k], cmd)
    z = abs((e - a) / se).max()
    c.checked += 1
    if not z <= float(m.group(5)):
        c.failures.append(f"robust MC: largest |z| {z:.2f} of 12, README says within +-{m.group(5)}")


def _crossing(v, d):
    """The first v (linear interpolation) where d turns negative, as analysis/relaxed.py's `crossing`."""
    return next((v[k - 1] + (v[k] - v[k - 1]) * d[k - 1] / (d[k - 1] - d[k])
                 for k in range(1, len(v)) if d[k - 1] >= 0 > d[k]), float("nan"))


def check_captions(c: Checker, full: bool) -> None:
    """The figure captions of "Relaxed assumptions (figures)" and the Monte-Carlo paragraph's eta losses."""
    ideal = _analytic_on_table1(c)
    res = lambda r: _analytic_on_table1(c, f"--an-residual-db={r}")
    m = c.phrase(r"\(JTDORA ([0-9.]+) -> [0-9.]+ bit/s/Hz\), at -20 dB\s+JTDORA loses [0-9.]+ \(([0-9.]+) %\)")
    if m:
        c.printed("residual: JTDORA ideal", m.group(1), ideal["JTDORA"]["asr_analytic"], "simulate (asr_analytic)")
        c.printed("residual -20 dB: JTDORA loss %", m.group(2),
                  100 * (1 - res(-20)["JTDORA"]["asr_analytic"] / ideal["JTDORA"]["asr_analytic"]), "simulate --an-residual-db -20")
    m = c.phrase(r"TDPC, which sends no AN, is unaffected \(([0-9.]+)\)")
    grid = list(range(-60, 1)) if full else [-60, -30, -20, -13, -10, -5, 0]
    vals = _pmap(res, grid)
    if m:
        for r, v in zip(grid, vals):
            c.printed(f"residual {r} dB: TDPC", m.group(1), v["TDPC"]["asr_analytic"], f"simulate --an-residual-db {r}")
    if c.phrase(r"ANOPC, ANTD and ANERA are below TDPC at every residual"):
        c.checked += 1
        bad = [(r, n) for r, v in zip(grid, vals) for n in ("ANOPC", "ANTD", "ANERA")
               if not v[n]["asr_analytic"] < v["TDPC"]["asr_analytic"]]
        if bad:
            c.failures.append(f"residual: not below TDPC at {bad[:4]}")
    # Eve not where the design put her: the minimum over the 5 m grid points within 2.5 m of the circle.
    m = c.phrase(r"With Eve 50 m off, JTDORA drops from ([0-9.]+) to\s+([0-9.]+) bit/s/Hz \(-([0-9]+) %\), "
                 r"TDPC from ([0-9.]+) to ([0-9.]+) \(-([0-9]+) %\)")
    m2 = c.phrase(r"JTDORA falls below ANOPC\s+beyond r = ([0-9.]+) m")
    pts = [(float(x), float(y)) for x in range(-100, 201, 5) for y in range(-100, 101, 5)]
    radii = list(range(0, 101, 5)) if full else [35, 40, 45, 50]
    near = {r: [p for p in pts if abs(((p[0] - 100) ** 2 + p[1] ** 2) ** 0.5 - r) <= 2.5] for r in radii}
    allp = sorted({p for r in radii for p in near[r] if p != (0.0, 0.0)})
    got = dict(zip(allp, _pmap(lambda p: _analytic_on_table1(c, "--eve-true-xy-m", f"{p[0]:g},{p[1]:g}"), allp)))
    worst = {r: {n: min(got[p][n]["asr_analytic"] for p in near[r] if p in got) for n in SCHEMES} for r in radii}
    cmd = "simulate --eve-true-xy-m X,Y (min over the 5 m grid within 2.5 m of the circle)"
    if m:
        for n, g0, g1, gp in [("JTDORA", 1, 2, 3), ("TDPC", 4, 5, 6)]:
            c.printed(f"Eve 50 m off: {n} ideal", m.group(g0), ideal[n]["asr_analytic"], cmd)
            c.printed(f"Eve 50 m off: {n}", m.group(g1), worst[50][n], cmd)
            c.printed(f"Eve 50 m off: {n} loss %", m.group(gp), 100 * (1 - worst[50][n] / ideal[n]["asr_analytic"]), cmd)
    if m2:
        c.printed("JTDORA below ANOPC beyond r (m)", m2.group(1),
                  _crossing(radii, [worst[r]["JTDORA"] - worst[r]["ANOPC"] for r in radii]), cmd)
    # Rician fading.
    ric = lambda k: _analytic_on_table1(c, "--rician-k-db", str(k))
    ks = list(range(0, 31))
    rv = dict(zip(ks, _pmap(ric, ks)))
    m = c.phrase(r"At K = 6 dB JTDORA drops from ([0-9.]+) to ([0-9.]+) bit/s/Hz \(-([0-9.]+) %\)\s+"
                 r"and TDPC from ([0-9.]+) to ([0-9.]+) \(-([0-9.]+) %\)")
    j0, t0 = ideal["JTDORA"]["asr_analytic"], ideal["TDPC"]["asr_analytic"]
    j6, t6 = rv[6]["JTDORA"]["asr_analytic"], rv[6]["TDPC"]["asr_analytic"]
    if m:
        c.printed("K = 6 dB: JTDORA ideal", m.group(1), j0, "simulate")
        c.printed("K = 6 dB: JTDORA loss %", m.group(3), 100 * (1 - j6 / j0), "simulate --rician-k-db 6")
        c.printed("K = 6 dB: TDPC ideal", m.group(4), t0, "simulate")
        c.printed("K = 6 dB: TDPC loss %", m.group(6), 100 * (1 - t6 / t0), "simulate --rician-k-db 6")
    m = c.phrase(r"shrinks from ([0-9.]+) to ([0-9.]+)\*\*, and it is gone below\s+K = ([0-9.]+) dB")
    if m:
        c.printed("JTDORA - TDPC ideal", m.group(1), j0 - t0, "simulate")
        c.printed("JTDORA - TDPC at K = 6 dB", m.group(2), j6 - t6, "simulate --rician-k-db 6")
        c.printed("K where JTDORA's advantage over TDPC ends (dB)", m.group(3),
                  _crossing([-k for k in ks][::-1], [rv[k]["JTDORA"]["asr_analytic"] - rv[k]["TDPC"]["asr_analytic"]
                                                     for k in ks][::-1]) * -1, "simulate --rician-k-db 0..30")
    if c.phrase(r"Above about 20 dB the losses are below 1 %"):
        c.checked += 1
        bad = [(k, n) for k in range(20, 31) for n in SCHEMES
               if not rv[k][n]["asr_analytic"] > 0.99 * ideal[n]["asr_analytic"]]
        if bad:
            c.failures.append(f"Rician: loss >= 1 % at {bad[:4]}")
    m = c.phrase(r"fading alone \(K = 6 dB\) costs JTDORA ([0-9.]+) bit/s/Hz \(([0-9.]+) %\) and TDPC\s+([0-9.]+) \(([0-9.]+) %\)")
    if m:
        c.printed("fading alone: JTDORA cost", m.group(1), j0 - j6, "simulate --rician-k-db 6")
        c.printed("fading alone: JTDORA %", m.group(2), 100 * (1 - j6 / j0), "simulate --rician-k-db 6")
        c.printed("fading alone: TDPC cost", m.group(3), t0 - t6, "simulate --rician-k-db 6")
        c.printed("fading alone: TDPC %", m.group(4), 100 * (1 - t6 / t0), "simulate --rician-k-db 6")
    # Estimated cancellation.
    def ls(l):
        sc = _scenario(c, f'[simulation]\ncoherence_symbols = {l}\n[bob]\nan_cancellation = "estimated"\n')
        return asr_of(c.run_json("simulate", sc, "--schedule", _schedule_file(c), "--scheme", "all",
                                 "--trials", str(50 * l * max(1, -(-3 // l))), "--batches", "50", "--quiet"))
    m = c.phrase(r"0\.3213 at L = 100 \(-([0-9.]+) %\)")
    lv = dict(zip([2, 50, 70, 100], _pmap(ls, [2, 50, 70, 100])))
    if m:
        c.printed("LS L = 100: JTDORA loss %", m.group(1),
                  100 * (1 - lv[100]["JTDORA"]["asr_analytic"] / j0), "simulate ls.toml (L = 100)")
    m = c.phrase(r"it falls below TDPC \(([0-9.]+), unaffected.*?for blocks shorter than about ([0-9]+) symbols")
    if m:
        c.printed("LS: TDPC", m.group(1), lv[50]["TDPC"]["asr_analytic"], "simulate ls.toml (L = 50)")
        d = [lv[l]["JTDORA"]["asr_analytic"] - lv[l]["TDPC"]["asr_analytic"] for l in (50, 70)]
        cross = 50 + 20 * -d[0] / (d[1] - d[0]) if d[0] < 0 <= d[1] else float("nan")
        c.checked += 1
        if not abs(cross - float(m.group(2))) <= 5:
            c.failures.append(f"LS: JTDORA = TDPC at L = {cross:.1f} (between the grid's 50 and 70), README: about {m.group(2)}")
    if c.phrase(r"at L = 2 every AN scheme's signed rate is negative"):
        c.checked += 1
        bad = [n for n in SCHEMES[:4] if not lv[2][n]["asr_signed_analytic"] < 0]
        if bad:
            c.failures.append(f"LS L = 2: signed rate not negative for {bad}")
    # Joint Eve against eta (closed forms; the design does not depend on eta).
    m = c.phrase(r"([0-9.]+) % of the\s+ASR at eta = 2\.5, ([0-9.]+) % at 3\.5, ([0-9.]+) % at 3\.8")
    if m:
        for g, eta in [(1, "2.5"), (2, "3.5"), (3, "3.8")]:
            s = asr_of(c.run_json("simulate", "--scheme", "JTDORA", "--eta", eta, "--trials", "150", "--batches", "50",
                                  "--quiet"))["JTDORA"]
            c.printed(f"joint Eve loss % at eta = {eta}", m.group(g),
                      100 * (1 - s["asr_joint_eve_analytic"] / s["asr_analytic"]), f"simulate --eta {eta}")
    m = c.phrase(r"0\.3274 analytic, [0-9.]+ simulated, ([0-9.]+) %\)")
    if m:
        s = ideal["JTDORA"]
        c.printed("joint Eve cost %", m.group(1), 100 * (1 - s["asr_joint_eve_analytic"] / s["asr_analytic"]), "simulate")


def check_impairment_example(c: Checker, full: bool) -> None:
    """The example line under "Relaxed assumptions" and "the three impairments together cost 17 %"."""
    m = c.phrase(r"JTDORA\s+([0-9.]+)\s+([0-9.]+)\s+([0-9.]+)\s+([0-9.]+) \+- ([0-9.]+)\n")
    if not m:
        return
    trials = "1e5" if full else "2e3"
    cmd = f"simulate --trials {trials} --rician-k-db 6 --an-residual-db -30 --eve-true-xy-m 80,20"
    s = asr_of(c.run_json("simulate", "--trials", trials, "--rician-k-db", "6", "--an-residual-db=-30",
                          "--eve-true-xy-m", "80,20", "--quiet"))["JTDORA"]
    c.printed("impairments: designed ASR", m.group(1), s["asr_ideal"], cmd)
    c.printed("impairments: realised (cf)", m.group(2), s["asr_analytic"], cmd)
    c.printed("impairments: realised D (cf)", m.group(3), s["asr_signed_analytic"], cmd)
    if full:
        c.printed("impairments: realised D (MC)", m.group(4), s["asr_signed_empirical"], cmd)
        c.printed("impairments: 95 % CI", m.group(5), 1.96 * s["asr_empirical_stderr"], cmd)
    else:
        c.within("impairments: realised D (MC, small trials)", s["asr_signed_analytic"], s["asr_signed_empirical"],
                 s["asr_empirical_stderr"], cmd)
    m2 = c.phrase(r"The three impairments together cost JTDORA ([0-9]+) % of its designed\s+ASR")
    if m2:
        c.printed("three impairments: JTDORA %", m2.group(1), 100 * (1 - s["asr_analytic"] / s["asr_ideal"]), cmd)


def check_trajectory_facts(c: Checker) -> None:
    """The T = 100 s detour, the baseline's hover threshold and JTDORA's hover points."""
    m = c.phrase(r"at 100 s the\s+101 hops add up to ([0-9]+) m, enough for a detour of up to ([0-9]+) m from the line,\s+"
                 r"and JTDORA uses ([0-9.]+) m of it")
    if m:
        hop = 4 * 100 / 100
        c.printed("T = 100 s: path length (m)", m.group(1), 101 * hop, "V T (N + 1) / N")
        c.printed("T = 100 s: largest detour (m)", m.group(2), ((101 * hop / 2) ** 2 - 200 ** 2) ** 0.5, "closed form")
        sch = asr_of(c.run_json("solve", "--scheme", "JTDORA", "--duration-s", "100", "--per-slot"))["JTDORA"]["schedule"]
        c.printed("T = 100 s: JTDORA's detour towards Bob (m)", m.group(3), 50 - min(sch["x"]),
                  "solve --duration-s 100 --per-slot")
    m = c.phrase(r"T >= ([0-9.]+) s\.\*\* With discrete hops a waypoint lands on the point above Bob\s+"
                 r"iff ceil\(([0-9.]+)/d\) <= 50")
    if m:
        dist = (50 ** 2 + 200 ** 2) ** 0.5
        c.printed("distance start -> above Bob (m)", m.group(2), dist, "hypot(50, 200)")
        c.printed("baseline hover threshold T (s)", m.group(1), dist / 50 * 100 / 4, "ceil(dist/d) <= 50, d = V T / N")
    m = c.phrase(r"at \((-[0-9.]+), 0\) for T = 110 s, \((-[0-9.]+), 0\) at\s+120 s, \((-[0-9.]+), 0\) at 140 s, "
                 r"\((-[0-9.]+), 0\) at 160 s")
    if m:
        from collections import Counter
        for g, t in [(1, "110"), (2, "120"), (3, "140"), (4, "160")]:
            sch = asr_of(c.run_json("solve", "--scheme", "JTDORA", "--duration-s", t, "--per-slot"))["JTDORA"]["schedule"]
            (hx, hy), _ = Counter((round(x, 1), round(y, 1)) for x, y in zip(sch["x"], sch["y"])).most_common(1)[0]
            c.printed(f"T = {t} s: JTDORA hover x (most visited waypoint, m)", m.group(g), hx,
                      f"solve --duration-s {t} --per-slot")


def check_robust_sentences(c: Checker) -> None:
    """The robust-design sentences that restate the tables (solved again, not read from the table)."""
    def wc(scheme: str, r: str) -> float:
        s = asr_of(c.run_json("solve", "--scheme", "JTDORA,RJTDORA", "--eve-uncertainty-m", r))
        return s[scheme].get("asr_worst_case", s[scheme]["asr"]), s[scheme].get("asr_ideal", s[scheme]["asr"])
    m = c.phrase(r"\+([0-9.]+) % at\s+r = 10 m, \+([0-9.]+) % at 25 m, \+([0-9.]+) % at 50 m, for ([0-9.]+)-([0-9.]+) % "
                 r"of nominal ASR")
    m2 = c.phrase(r"\(([0-9.]+) / ([0-9.]+) / ([0-9.]+) at r = 25 / 50 / 100 m against JTDORA's ([0-9.]+) /\s+"
                  r"([0-9.]+) / ([0-9.]+)\)")
    v = {r: (wc("JTDORA", r), wc("RJTDORA", r)) for r in ("10", "25", "50", "100")}
    cmd = "solve --scheme JTDORA,RJTDORA --eve-uncertainty-m R"
    if m:
        for g, r in [(1, "10"), (2, "25"), (3, "50")]:
            (jw, _), (rw, _) = v[r]
            c.printed(f"robust r = {r} m: gain %", m.group(g), 100 * (rw / jw - 1), cmd)
        given = [100 * (1 - v[r][1][1] / v[r][0][1]) for r in ("10", "25", "50")]
        c.printed("robust: nominal given up, least %", m.group(4), min(given), cmd)
        c.printed("robust: nominal given up, most %", m.group(5), max(given), cmd)
    if m2:
        for g, r in [(1, "25"), (2, "50"), (3, "100")]:
            c.printed(f"robust r = {r} m: RJTDORA worst case", m2.group(g), v[r][1][0], cmd)
            c.printed(f"robust r = {r} m: JTDORA worst case", m2.group(g + 3), v[r][0][0], cmd)


def check_corrections(c: Checker) -> None:
    """Corrections to the paper: TDPC at high power, the no-AN corner, the inner passes."""
    m = c.phrase(r"now it reaches ([0-9.]+) at 30-60 dBm")
    if m:
        for p in ("30", "45", "60"):
            c.printed(f"TDPC at {p} dBm", m.group(1),
                      asr_of(c.run_json("solve", "--scheme", "TDPC", "--p-ave-dbm", p))["TDPC"]["asr"],
                      f"solve --scheme TDPC --p-ave-dbm {p}")
    m = c.phrase(r"lambda = 0\.9 this lifts it from ([0-9.]+) \(exactly TDPC with 0\.9 P_ave\) to\s+([0-9.]+)\.")
    if m:
        import math
        p = f"{-5 + 10 * math.log10(0.9):.12f}"
        c.printed("TDPC with 0.9 P_ave at -5 dBm", m.group(1),
                  asr_of(c.run_json("solve", "--scheme", "TDPC", f"--p-ave-dbm={p}"))["TDPC"]["asr"],
                  f"solve --scheme TDPC --p-ave-dbm {p}")
        c.printed("JTDORA at -5 dBm, lambda 0.9", m.group(2),
                  asr_of(c.run_json("solve", "--scheme", "JTDORA", "--p-ave-dbm=-5", "--lambda", "0.9"))["JTDORA"]["asr"],
                  "solve --p-ave-dbm -5 --lambda 0.9")
    m = c.phrase(r"On Table 1 this takes JTDORA from ([0-9]+) to\s+([0-9]+)\s+iterations at the same ASR \(([0-9.]+)\)")
    if m:
        one = asr_of(c.run_json("solve", _scenario(c, "[solver]\ninner_passes = 1\n"), "--scheme", "JTDORA"))["JTDORA"]
        dflt = asr_of(c.run_json("solve", "--scheme", "JTDORA"))["JTDORA"]
        c.printed("JTDORA iterations, inner_passes = 1", m.group(1), one["iterations"], "solve (inner_passes = 1)")
        c.printed("JTDORA iterations, default", m.group(2), dflt["iterations"], "solve")
        c.printed("JTDORA ASR, inner_passes = 1", m.group(3), one["asr"], "solve (inner_passes = 1)")
        c.printed("JTDORA ASR, default", m.group(3), dflt["asr"], "solve")


def _sweep_abs_z(c: Checker, *args: str):
    """|z| of the signed ASR at every computed (point, scheme) of `uavsec sweep ARGS --trials 1e5` (h5py)."""
    try:
        import h5py
        import numpy as np
    except ImportError:
        c.failures.append(f"`sweep {' '.join(args)}` needs h5py to read (run --full with a venv of analysis/requirements.txt)")
        return None
    _scenario(c, "")
    fd, out = tempfile.mkstemp(suffix=".h5", dir=c.tmp.name)
    os.close(fd)
    os.unlink(out)
    c.run("sweep", *args, "--scheme", "all", "--trials", "1e5", "--quiet", "--output", out)
    with h5py.File(out, "r") as f:
        g = f["sweep"]
        a, e, se = (g[k][()] for k in ("asr_signed_analytic", "asr_signed_empirical", "asr_signed_stderr"))
    z = np.abs((e - a) / se)
    return z[np.isfinite(z)]


def check_figure_runs_z(c: Checker) -> None:
    """--full only: the largest |z| of the relaxed-assumption figures' Monte-Carlo sweeps."""
    m = c.phrase(r"in these runs every \|z\| < ([0-9.]+)\.")
    if m:
        for args in (["--axis", "bob.an_residual_db=-60,-30,-20,-10,-5,0"],
                     ["--axis", "geometry.eve_true_xy_m.x=100,90,75,50,25,5"]):
            z = _sweep_abs_z(c, *args)
            c.checked += 1
            if z is not None and not z.max() < float(m.group(1)):
                c.failures.append(f"sweep {' '.join(args)} --trials 1e5: largest |z| {z.max():.2f}, README: < {m.group(1)}")
    m = c.phrase(r"sit on their closed forms \(largest \|z\| ([0-9.]+)\)")
    if m:
        z = _sweep_abs_z(c, "--axis", "channel.rician_k_db=0,3,6,10,15,20,30,inf")
        if z is not None:
            c.printed("Rician MC: largest |z|", m.group(1), z.max(), "sweep --axis channel.rician_k_db=... --trials 1e5")
    m = c.phrase(r"The Monte Carlo matches\s+\(largest \|z\| ([0-9.]+) over ([0-9]+) points\)")
    if m:
        ls = _scenario(c, '[bob]\nan_cancellation = "estimated"\n')
        z = _sweep_abs_z(c, ls, "--axis", "simulation.coherence_symbols=2,5,10,20,50,100,200,1000")
        if z is not None:
            cmd = "sweep ls.toml --axis simulation.coherence_symbols=... --trials 1e5"
            c.printed("LS MC: largest |z|", m.group(1), z.max(), cmd)
            c.printed("LS MC: points", m.group(2), z.size, cmd)


def check_validate_example(c: Checker) -> None:
    """`validate` on the impairment example (1e5 symbols, 2 s: run in both modes, exactly as printed)."""
    m = c.phrase(r"--eve-true-xy-m 80,20` passes \(([0-9]+) tests, smallest p = ([0-9.e-]+) against a level of\s+([0-9.e-]+)\)")
    if not m:
        return
    cmd = "validate --trials 1e5 --rician-k-db 6 --an-residual-db -30 --eve-true-xy-m 80,20"
    doc = c.run_json("validate", "--trials", "1e5", "--rician-k-db", "6", "--an-residual-db=-30", "--eve-true-xy-m", "80,20")
    c.printed("validate example: tests", m.group(1), doc["decision_rule"]["tests"], cmd)
    v = {s["name"]: s["validation"] for s in doc["schemes"]}
    c.checked += 1
    if not doc["pass"]:
        c.failures.append(f"`{cmd}` fails")
    sci = lambda x: f"{x:.1e}".replace("e-0", "e-")
    for what, got, want in [("smallest p", sci(min(s["min_p_value"] for s in v.values())), m.group(2)),
                            ("JTDORA's level", sci(v["JTDORA"]["rule"]["per_test_alpha"]), m.group(3))]:
        c.checked += 1
        if c.show:
            print(f"validate example: {what}: {got} (README {want}; {cmd})")
        if got != want:
            c.failures.append(f"validate example: {what}: README says {want}, `{cmd}` gives {got}")



def _worst_eve_asr(sch: dict, eves: list[tuple[float, float]], gamma0: float, h: float) -> float:
    """(1/N) sum_n 0.5 [log2(1 + gB) - max_k log2(1 + gE_k)]^+ (eq. (11), Eves placed; Bob at (0, 0))."""
    from math import log2
    total = 0.0
    n = len(sch["x"])
    for x, y, pa, pb, a in zip(sch["x"], sch["y"], sch["pa"], sch["pb"], sch["alpha"]):
        hab = gamma0 / (x * x + y * y + h * h)
        g1, g2 = pa * hab, pb * hab
        bob = (1 + g1 + g2 + a * g1 * g2) / (1 + g2 + (1 - a) * g1)
        eve = max((1 + pa * gamma0 / ((x - ex) ** 2 + (y - ey) ** 2 + h * h))
                  / (1 + (1 - a) * pa * gamma0 / ((x - ex) ** 2 + (y - ey) ** 2 + h * h)) for ex, ey in eves)
        total += max(0.0, 0.5 * (log2(bob) - log2(eve)))
    return total / n


def check_several_eves(c: Checker) -> None:
    """Several Eves: JTDORA designed for three Eves vs designed for (100, 0) alone, both against the worst."""
    m = c.phrase(r"JTDORA designed for the three Eves reaches ([0-9.]+) bit/s/Hz against the worst of them;\s+"
                 r"JTDORA designed for \(100, 0\) alone gets ([0-9.]+) against the same worst Eve \(([0-9.]+) against\s+"
                 r"\(100, 0\) alone\)")
    if not m:
        return
    eves = [(100.0, 0.0), (-100.0, 0.0), (0.0, 150.0)]
    sc = _scenario(c, "[geometry]\nextra_eves_xy_m = [[-100.0, 0.0], [0.0, 150.0]]\n")
    three = asr_of(c.run_json("solve", sc, "--scheme", "JTDORA", "--per-slot"))["JTDORA"]
    one = asr_of(c.run_json("solve", "--scheme", "JTDORA", "--per-slot"))["JTDORA"]
    gamma0, h = 1e8, 100.0  # scenarios/paper.toml: gamma0_db = 80, height_m = 100
    mine = _worst_eve_asr(three["schedule"], eves, gamma0, h)
    c.checked += 1
    if abs(mine - three["asr"]) > 1e-9:
        c.failures.append(f"several Eves: the script's worst-Eve ASR {mine} != solve's {three['asr']}")
    cmd = "solve SC --scheme JTDORA (SC: extra_eves_xy_m = [[-100, 0], [0, 150]])"
    c.printed("several Eves: JTDORA for three, against the worst", m.group(1), three["asr"], cmd)
    c.printed("several Eves: JTDORA for (100, 0), against the worst of three", m.group(2),
              _worst_eve_asr(one["schedule"], eves, gamma0, h), "solve --scheme JTDORA --per-slot, placed Eves")
    c.printed("several Eves: JTDORA for (100, 0), against (100, 0)", m.group(3), one["asr"], "solve --scheme JTDORA")
