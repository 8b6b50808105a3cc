#!/usr/bin/env python3
"""Redraw the paper's figures from uavsec HDF5 files.

    python analysis/figures.py sweep.h5 run.h5 --out figures/

    python analysis/figures.py sweep.h5 run.h5 --map map.h5 --out figures/

sweep.h5: `uavsec sweep --duration-s 100:160:10 --p-ave-dbm -5,0,5,10 --lambda 0.5,0.9 --output sweep.h5`
run.h5:   `uavsec simulate --trials 1e5 --scheme all --output run.h5`
map.h5:   `uavsec sweep --axis geometry.eve_xy_m.x=-200:200:10 --axis geometry.eve_xy_m.y=-200:200:10 --output map.h5`
robust.h5: `uavsec sweep --axis geometry.eve_uncertainty_m=0,10,25,50,100 --scheme JTDORA,RJTDORA,TDPC --output robust.h5`
mc.h5:     the same sweep with `worst.toml` (`[geometry]` `eve_at_worst_point = true`) and `--trials 1e5`: Monte
           Carlo with Eve at each slot's worst point of the disk (`--robust robust.h5 --robust-mc mc.h5`)

Figures (PNG): convergence (paper Fig. 2), trajectories (Fig. 3), ASR vs T
(Fig. 4), ASR vs P_ave (Fig. 5), Monte Carlo vs analytic per slot, the
joint-Eve secrecy loss against eta, and (with --map) the secrecy map: ASR over
Eve's position; (with --robust) worst-case ASR against Eve's uncertainty radius r and the
robust trajectories with the disk drawn.

Short packets (fbl.py): --fbl-ast-n (sweep over fbl.blocklength: AST vs n, ASR dashed),
--fbl-ail-k (sweep with --blocklength over channel.rician_k_db: AIL and Bob's BLER vs K),
--fbl-schedule (solve file with JTDORA and FJTDORA and --blocklength: trajectories and powers).

Sweep arrays are indexed by the axes named in the `axes` attribute of
/sweep (dotted scenario fields), then scheme, then slot or iteration.
"""
from __future__ import annotations

import argparse
import os
from contextlib import nullcontext
import sys
import warnings

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fbl  # noqa: E402
import relaxed  # noqa: E402
from figcommon import SCHEME_STYLE, _axes, _names, _nearest, _save, _scenario_attr  # noqa: E402

DURATION, POWER, LAMBDA = "mobility.duration_s", "power.p_ave_dbm", "power.lambda"


def _pick(g, var: str, want: dict[str, float], keep: str | None = None) -> np.ndarray:
    """`var` with every axis but `keep` fixed at the value nearest `want` (default: the first).

    Keys of `want` that are not axes of the file are ignored."""
    idx = []
    for a in _axes(g):
        if a == keep:
            idx.append(slice(None))
        else:
            idx.append(_nearest(g[a][()], want[a]) if a in want else 0)
    return g[var][tuple(idx)]


class Skip(Exception):
    """A figure the file's axes do not allow (main prints a one-line note and goes on)."""


def _need(g, axis: str, figure: str) -> None:
    if axis not in _axes(g):
        raise Skip(f"{figure} needs the sweep axis {axis}; the file has {', '.join(_axes(g)) or 'none'}")


def _fixed(g, want: dict[str, float], *keep: str | None) -> str:
    """The values the axes not in `keep` are held at, for a title ("" when none)."""
    parts = []
    for a in _axes(g):
        if a not in keep:
            v = g[a][()]
            parts.append(f"{a} = {v[_nearest(v, want[a]) if a in want else 0]:g}")
    return ", ".join(parts)


WANT = {POWER: 0.0, LAMBDA: 0.5, DURATION: 120.0}


def fig_asr_vs_axis(sweep: h5py.File, out: str, axis: str, name: str | None = None) -> str:
    """ASR of every scheme against one sweep axis, the other axes at the Table-1 value or their first."""
    g = sweep["sweep"]
    _need(g, axis, "ASR vs " + axis)
    v = g[axis][()]
    names = _names(g["scheme"])
    asr = _pick(g, "asr", WANT, keep=axis)
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, n in enumerate(names):
        ax.plot(v, asr[:, k], label=n, **SCHEME_STYLE.get(n, {}))
    ax.set_xlabel(axis)
    ax.set_ylabel("ASR (bit/s/Hz)")
    fixed = _fixed(g, WANT, axis)
    ax.set_title(f"ASR vs {axis}" + (f" ({fixed})" if fixed else ""), fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return _save(fig, out, name or f"asr_vs_{axis.replace('.', '_')}.png")


def fig_asr_vs_duration(sweep: h5py.File, out: str) -> str:
    g = sweep["sweep"]
    _need(g, DURATION, "asr_vs_duration.png")
    t = g[DURATION][()]
    names = _names(g["scheme"])
    asr = _pick(g, "asr", WANT, keep=DURATION)
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, name in enumerate(names):
        ax.plot(t, asr[:, k], label=name, **SCHEME_STYLE.get(name, {}))
    ax.set_xlabel("mission time T (s)")
    ax.set_ylabel("ASR (bit/s/Hz)")
    fixed = _fixed(g, WANT, DURATION)
    ax.set_title("ASR vs mission time" + (f" ({fixed})" if fixed else ""), fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return _save(fig, out, "asr_vs_duration.png")


def fig_asr_vs_power(sweep: h5py.File, out: str) -> str:
    g = sweep["sweep"]
    _need(g, POWER, "asr_vs_power.png")
    p = g[POWER][()]
    lam = g[LAMBDA][()] if LAMBDA in _axes(g) else [None]
    names = _names(g["scheme"])
    fig, ax = plt.subplots(figsize=(6, 4))
    for il, l in enumerate(lam):
        ls = "-" if il == 0 else "--"
        want = dict(WANT) if l is None else {**WANT, LAMBDA: l}
        asr = _pick(g, "asr", want, keep=POWER)
        for k, name in enumerate(names):
            if name == "TDPC" and il > 0:
                continue  # TDPC does not depend on lambda
            label = name if name == "TDPC" or l is None else f"{name}, lambda={l:g}"
            ax.plot(p, asr[:, k], ls, label=label, **SCHEME_STYLE.get(name, {}))
    ax.set_xlabel("average network power P_ave (dBm)")
    ax.set_ylabel("ASR (bit/s/Hz)")
    fixed = _fixed(g, WANT, POWER, LAMBDA)
    ax.set_title("ASR vs P_ave" + (f" ({fixed})" if fixed else ""), fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    return _save(fig, out, "asr_vs_power.png")


def fig_trajectories(sweep: h5py.File, out: str) -> str:
    """JTDORA's (and the baseline's) trajectory at up to four mission times, or at
    each value of the first axis when T is not an axis."""
    g = sweep["sweep"]
    names = _names(g["scheme"])
    kj = names.index("JTDORA") if "JTDORA" in names else 0
    kb = names.index("ANERA") if "ANERA" in names else None
    axes = _axes(g)
    bob = _scenario_attr(sweep, "geometry.bob_xy_m", [0.0, 0.0])
    eve = _scenario_attr(sweep, "geometry.eve_xy_m", [100.0, 0.0])
    if DURATION in axes:
        vary, wants = DURATION, [100.0, 110.0, 120.0, 140.0]
    elif axes:
        vary, wants = axes[0], list(g[axes[0]][()][:4])
    else:
        vary, wants = None, [None]
    fig, ax = plt.subplots(figsize=(5.5, 6))
    seen = set()
    for j, want in enumerate(wants):
        at = dict(WANT) if vary is None else {**WANT, vary: want}
        i = None if vary is None else _nearest(g[vary][()], want)
        if i in seen:
            continue
        seen.add(i)
        x, y = _pick(g, "x", at), _pick(g, "y", at)
        tag = "" if vary is None else f", {'T' if vary == DURATION else vary}={g[vary][i]:g}"
        c = f"C{j}"
        ax.plot(x[kj], y[kj], "-", color=c, label=f"{names[kj]}{tag}")
        if kb is not None:
            ax.plot(x[kb], y[kb], ":", color=c, label=f"baseline{tag}")
    ax.plot(*bob, "k^", ms=10, label="Bob")
    ax.plot(*eve, "rx", ms=10, mew=2, label="Eve")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fixed = _fixed(g, WANT, vary)
    ax.set_title("Alice's trajectory" + (f" ({fixed})" if fixed else ""), fontsize=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return _save(fig, out, "trajectories.png")


def fig_convergence(run: h5py.File, sweep: h5py.File, out: str) -> str:
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for name, g in run["schemes"].items():
        if "convergence" not in g:
            continue
        h = g["convergence/asr"][()]
        ax1.plot(np.arange(len(h)), h, label=name, **SCHEME_STYLE.get(name, {}))
    t = _scenario_attr(run, "mobility.duration_s", float("nan"))
    ax1.set_title(f"all schemes, T = {t:g} s")
    sw = sweep["sweep"]
    names = _names(sw["scheme"])
    axes = _axes(sw)
    vary = DURATION if DURATION in axes else (axes[0] if axes else None)
    if "history" in sw and "JTDORA" in names and vary is not None:
        k = names.index("JTDORA")
        for v in sw[vary][()]:
            at = {**WANT, vary: v}
            n = int(_pick(sw, "iterations", at)[k])
            h = _pick(sw, "history", at)[k, : n + 1]
            label = f"T = {v:g} s" if vary == DURATION else f"{vary} = {v:g}"
            ax2.plot(np.arange(n + 1), h, marker="o", ms=3, label=label)
        ax2.set_title("JTDORA for several mission times" if vary == DURATION else f"JTDORA against {vary}",
                      fontsize=9)
    for ax in (ax1, ax2):
        ax.set_xlabel("BCD iteration")
        ax.set_ylabel("true ASR (bit/s/Hz)")
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.suptitle("Convergence of the true ASR")
    return _save(fig, out, "convergence.png")


def sweep_figures(sweep: h5py.File, run: h5py.File, out: str, note=print) -> list[str]:
    """Every main-sweep figure the file's axes allow; `note` gets one line per figure skipped.

    asr_vs_duration needs the axis mobility.duration_s, asr_vs_power power.p_ave_dbm (lines per
    power.lambda when that is an axis too); every other axis gets its own ASR-vs-axis figure; the
    trajectories and the convergence figure work with any axes."""
    made = []
    figs = [lambda: fig_asr_vs_duration(sweep, out), lambda: fig_asr_vs_power(sweep, out)]
    figs += [(lambda a=a: fig_asr_vs_axis(sweep, out, a)) for a in _axes(sweep["sweep"])
             if a not in (DURATION, POWER)]
    figs += [lambda: fig_trajectories(sweep, out), lambda: fig_convergence(run, sweep, out)]
    for f in figs:
        try:
            made.append(f())
        except Skip as e:
            note(f"skipping {e}")
    return made


def fig_secrecy_map(m: h5py.File, out: str) -> str:
    """ASR over Eve's position (a 2-D sweep over geometry.eve_xy_m.x/.y)."""
    g = m["sweep"]
    ax_x, ax_y = "geometry.eve_xy_m.x", "geometry.eve_xy_m.y"
    axes = _axes(g)
    if sorted(axes) != sorted([ax_x, ax_y]):
        raise ValueError(f"secrecy map needs axes {ax_x} and {ax_y}; the file has {axes}")
    names = _names(g["scheme"])
    asr = g["asr"][()].astype(float)
    bad = (g["skipped"][()] == 1) | (g["done"][()] == 0)
    if axes[0] != ax_x:  # arrays as [x, y, ...]
        asr, bad = np.swapaxes(asr, 0, 1), bad.T
    asr[bad] = np.nan
    xs, ys = g[ax_x][()], g[ax_y][()]
    kj = names.index("JTDORA")
    bench = [k for k, n in enumerate(names) if n != "JTDORA"]
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the skipped point (Eve at Bob) is all-NaN
        best = np.nanmax(asr[..., bench], axis=-1) if bench else np.full(asr.shape[:2], np.nan)
    bob = _scenario_attr(m, "geometry.bob_xy_m", [0.0, 0.0])
    eve = _scenario_attr(m, "geometry.eve_xy_m", [100.0, 0.0])
    start = _scenario_attr(m, "geometry.start_xy_m", [50.0, 200.0])
    end = _scenario_attr(m, "geometry.end_xy_m", [50.0, -200.0])
    ix, iy = _nearest(xs, eve[0]), _nearest(ys, eve[1])
    tx = g["x"][ix, iy, kj] if axes[0] == ax_x else g["x"][iy, ix, kj]
    ty = g["y"][ix, iy, kj] if axes[0] == ax_x else g["y"][iy, ix, kj]
    panels = [(asr[..., kj], "JTDORA ASR", "viridis")]
    if bench:
        panels.append((best, "best benchmark ASR (" + ", ".join(names[k] for k in bench) + ")", "viridis"))
    if "TDPC" in names:
        panels.append((asr[..., kj] - asr[..., names.index("TDPC")], "JTDORA - TDPC (> 0: where AN pays)", "RdBu_r"))
    fig, axs = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.8), squeeze=False)
    vmax = np.nanmax([np.nanmax(p[0]) for p in panels[:2]])
    for ax, (z, title, cmap) in zip(axs[0], panels):
        span = float(np.nanmax(np.abs(z)))
        lim = dict(vmin=0.0, vmax=vmax) if cmap == "viridis" else dict(vmin=-span, vmax=span)
        im = ax.pcolormesh(xs, ys, z.T, shading="nearest", cmap=cmap, **lim)
        fig.colorbar(im, ax=ax, label="bit/s/Hz")
        ax.plot(tx, ty, "-", color="k", lw=3.0)
        ax.plot(tx, ty, "-", color="w", lw=1.5, label="JTDORA trajectory (nominal Eve)")
        ax.plot(*bob, "^", ms=9, mfc="w", mec="k", label="Bob")
        ax.plot(*eve, "X", ms=10, mfc="w", mec="k", label="nominal Eve")
        ax.plot(*start, "o", ms=7, mfc="w", mec="k", label="start")
        ax.plot(*end, "s", ms=7, mfc="w", mec="k", label="end")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("Eve x (m)")
        ax.set_ylabel("Eve y (m)")
        ax.set_aspect("equal")
    axs[0, 0].legend(fontsize=6, loc="lower left")
    fig.suptitle("Secrecy map: ASR over Eve's position")
    return _save(fig, out, "secrecy_map.png")


RADIUS = "geometry.eve_uncertainty_m"


def fig_robust(f: h5py.File, out: str, mc: h5py.File | None = None) -> str:
    """Worst-case ASR against r (with Monte Carlo at the worst point from `mc`), and
    RJTDORA's trajectory beside JTDORA's for r = 25 and 50 m with the disk drawn."""
    g = f["sweep"]
    for h in [g] + ([mc["sweep"]] if mc is not None else []):
        if _axes(h) != [RADIUS]:
            raise ValueError(f"the robust figure needs the one axis {RADIUS}; a file has {_axes(h)}")
    r, names = g[RADIUS][()], _names(g["scheme"])
    wc = g["asr_worst_case"][()]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.8))
    for k, name in enumerate(names):
        ax1.plot(r, wc[:, k], label=f"{name} (closed form)", **SCHEME_STYLE.get(name, {}))
    if mc is not None:
        h = mc["sweep"]
        if "asr_signed_empirical" not in h:
            raise ValueError("the Monte-Carlo file has no asr_signed_empirical (run the sweep with --trials)")
        for k, name in enumerate(_names(h["scheme"])):
            m, se = h["asr_signed_empirical"][:, k], h["asr_signed_stderr"][:, k]
            c = SCHEME_STYLE.get(name, {}).get("color")
            # What the signed estimate is unbiased for: the worst-case rate without [.]^+ per slot.
            ax1.plot(h[RADIUS][()], h["asr_signed_analytic"][:, k], ":", color=c, lw=1.2,
                     label=f"{name}, signed (no [.]^+)")
            ax1.errorbar(h[RADIUS][()], m, yerr=1.96 * se, fmt="none", ecolor=c, capsize=5)
            ax1.plot(h[RADIUS][()], m, "_", ms=16, mew=2, color=c)
    ax1.set_xlabel("radius r of Eve's uncertainty disk (m)")
    ax1.set_ylabel("worst-case ASR (bit/s/Hz)")
    note = "; bars: Monte Carlo (signed), Eve at each slot's worst point, 95 % CI" if mc is not None else ""
    ax1.set_title("Worst-case ASR over the disk" + note, fontsize=9)
    ax1.grid(True, alpha=0.3)
    ax1.legend(fontsize=7)
    bob = _scenario_attr(f, "geometry.bob_xy_m", [0.0, 0.0])
    eve = _scenario_attr(f, "geometry.eve_xy_m", [100.0, 0.0])
    kj = names.index("JTDORA")
    x, y = g["x"][()], g["y"][()]
    ax2.plot(x[0, kj], y[0, kj], "-", color=SCHEME_STYLE["JTDORA"]["color"], label="JTDORA (designed for r = 0)")
    if "RJTDORA" in names:
        kr = names.index("RJTDORA")
        for want, ls in [(25.0, "--"), (50.0, ":")]:
            i = _nearest(r, want)
            ax2.plot(x[i, kr], y[i, kr], ls, color=SCHEME_STYLE["RJTDORA"]["color"], lw=1.8,
                     label=f"RJTDORA, r = {r[i]:g} m")
            ax2.add_patch(plt.Circle(eve, r[i], fill=False, ls=ls, color="k", lw=1.0))
    ax2.plot(*bob, "k^", ms=10, label="Bob")
    ax2.plot(*eve, "rx", ms=10, mew=2, label="nominal Eve (disk centre)")
    ax2.set_xlabel("x (m)")
    ax2.set_ylabel("y (m)")
    ax2.set_title("Trajectories and Eve's uncertainty disks", fontsize=9)
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=7)
    return _save(fig, out, "robust_eve.png")


def fig_montecarlo(run: h5py.File, out: str) -> str | None:
    groups = [(n, g["montecarlo"]) for n, g in run["schemes"].items() if "montecarlo" in g]
    if not groups:
        return None
    fig, axes = plt.subplots(len(groups), 1, figsize=(7, 2.6 * len(groups)), squeeze=False)
    for ax, (name, mc) in zip(axes[:, 0], groups):
        t = run["schemes"][name]["t"][()]
        # The unclipped per-slot rate: its estimate is unbiased (clipping at 0 is not).
        ana = mc["rsec_signed_analytic"][()]
        emp = mc["rsec_signed_empirical"][()]
        se = mc["rsec_stderr"][()]
        ax.fill_between(t, emp - 1.96 * se, emp + 1.96 * se, color="C0", alpha=0.3, label="Monte Carlo 95 % CI")
        ax.plot(t, emp, ".", color="C0", ms=3, label="Monte Carlo")
        ax.plot(t, ana, "-", color="k", lw=1, label="closed form")
        ax.set_ylabel("R_sec (bit/s/Hz)")
        ax.set_title(f"{name}: per-slot secrecy rate before [.]^+")
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=7)
    return _save(fig, out, "montecarlo_vs_analytic.png")


def fig_joint_eve(run: h5py.File, out: str) -> str | None:
    if "joint_eve_vs_eta" not in run:
        return None
    g = run["joint_eve_vs_eta"]
    eta = g["eta"][()]
    names = _names(g["scheme"])
    loss = g["secrecy_loss"][()]
    fig, ax = plt.subplots(figsize=(6, 4))
    skipped = []
    for k, name in enumerate(names):
        if not np.any(loss[:, k] > 1e-12):
            skipped.append(name)  # no AN (TDPC): nothing for phase I to reveal (loss is rounding only)
            continue
        style = SCHEME_STYLE.get(name, {})
        ax.semilogy(eta, loss[:, k], label=f"{name} (closed form)", color=style.get("color"), lw=1.5)
        if "eta_mc" in g:
            l_mc = g["secrecy_loss_mc"][0, k]
            se = g["secrecy_loss_mc_stderr"][0, k]
            if l_mc > 0:
                ax.errorbar(g["eta_mc"][()], [l_mc], yerr=[[min(1.96 * se, 0.99 * l_mc)], [1.96 * se]],
                            fmt=style.get("marker", "o"), color=style.get("color"), capsize=3,
                            label=f"{name} (Monte Carlo, 95 % CI)")
    if skipped:
        ax.text(0.02, 0.02, f"zero loss (no AN): {', '.join(skipped)}", transform=ax.transAxes, fontsize=8)
    ax.set_xlabel("G2G path-loss exponent eta")
    ax.set_ylabel("ASR loss to the joint Eve (bit/s/Hz)")
    ax.set_title("Secrecy loss when Eve also uses phase I")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    return _save(fig, out, "joint_eve_loss_vs_eta.png")


RELAXED = [("rician", "channel.rician_k_db"), ("residual", "bob.an_residual_db"),
           ("coherence", "simulation.coherence_symbols"),
           ("eve-offset", "geometry.eve_true_xy_m.x/.y (2-D, around the designed Eve)")]


FBL = [("fbl-ast-n", "sweep over fbl.blocklength: AST vs n, ASR dashed"),
       ("fbl-ail-k", "sweep with --blocklength over channel.rician_k_db: AIL and Bob's BLER vs K"),
       ("fbl-schedule", "solve/simulate file with JTDORA and FJTDORA and --blocklength: trajectories and powers")]


def relaxed_figures(a) -> list[str]:
    """The relaxed-assumption figures asked for on the command line."""
    made = []
    for flag, fig in [("rician", relaxed.fig_asr_vs_rician), ("residual", relaxed.fig_asr_vs_residual),
                      ("coherence", relaxed.fig_asr_vs_coherence), ("eve_offset", None)]:
        path, mc_path = getattr(a, flag), getattr(a, flag + "_mc")
        if not path:
            continue
        with h5py.File(path, "r") as f, (h5py.File(mc_path, "r") if mc_path else nullcontext()) as mc:
            if fig is None:
                with h5py.File(a.eve_offset_bound, "r") as b:
                    made.append(relaxed.fig_eve_offset(f, b, a.out, mc))
            else:
                made.append(fig(f, a.out, mc))
    return made


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep", nargs="?", help="HDF5 file from `uavsec sweep`")
    ap.add_argument("run", nargs="?", help="HDF5 file from `uavsec simulate` (or `uavsec solve`)")
    ap.add_argument("--out", default="figures", help="output directory for the PNGs")
    ap.add_argument("--map", help="HDF5 file from a 2-D Eve-position sweep (secrecy map)")
    ap.add_argument("--robust", help="HDF5 file from a sweep over geometry.eve_uncertainty_m (robust design)")
    ap.add_argument("--robust-mc", help="the same sweep with --trials and geometry.eve_at_worst_point = true")
    for flag, what in RELAXED:
        ap.add_argument(f"--{flag}", help=f"sweep over {what} (relaxed.py); analytic lines")
        ap.add_argument(f"--{flag}-mc", help="the same kind of sweep with --trials: Monte-Carlo points")
    ap.add_argument("--eve-offset-bound", help="sweep over geometry.eve_uncertainty_m: the worst-case bound")
    for flag, what in FBL:
        ap.add_argument(f"--{flag}", help=what + " (fbl.py)")
    a = ap.parse_args(argv)
    relaxed_given = any(getattr(a, f.replace("-", "_")) for f, _ in RELAXED + FBL)
    if (a.sweep is None) != (a.run is None) or (a.sweep is None and not (a.map or a.robust or relaxed_given)):
        print("give SWEEP and RUN, or only --map / --robust / --rician / --residual / --coherence / --eve-offset"
              " / --fbl-ast-n / --fbl-ail-k / --fbl-schedule",
              file=sys.stderr)
        return 2
    if a.eve_offset and not a.eve_offset_bound:
        print("--eve-offset needs --eve-offset-bound (a sweep over geometry.eve_uncertainty_m)", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    made = []
    if a.sweep is not None:
        with h5py.File(a.sweep, "r") as sweep, h5py.File(a.run, "r") as run:
            if "sweep" not in sweep:
                print(f"{a.sweep}: not a uavsec sweep file (no /sweep group)", file=sys.stderr)
                return 2
            if "schemes" not in run:
                print(f"{a.run}: not a uavsec solve/simulate file (no /schemes group)", file=sys.stderr)
                return 2
            made += sweep_figures(sweep, run, a.out, note=lambda m: print(f"{a.sweep}: {m}", file=sys.stderr))
            for f in (fig_montecarlo, fig_joint_eve):
                p = f(run, a.out)
                if p is None:
                    print(f"{a.run}: no Monte-Carlo data; skipping {f.__name__}", file=sys.stderr)
                else:
                    made.append(p)
    if a.map:
        with h5py.File(a.map, "r") as m:
            made.append(fig_secrecy_map(m, a.out))
    if a.robust:
        with h5py.File(a.robust, "r") as f:
            if a.robust_mc:
                with h5py.File(a.robust_mc, "r") as mc:
                    made.append(fig_robust(f, a.out, mc))
            else:
                made.append(fig_robust(f, a.out))
    made += relaxed_figures(a)
    for flag, fig in [("fbl_ast_n", fbl.fig_ast_vs_blocklength), ("fbl_ail_k", fbl.fig_ail_vs_rician),
                      ("fbl_schedule", fbl.fig_fjtdora_schedule)]:
        if getattr(a, flag):
            with h5py.File(getattr(a, flag), "r") as f:
                try:
                    made.append(fig(f, a.out))
                except ValueError as e:
                    print(f"{getattr(a, flag)}: {e}", file=sys.stderr)
                    return 2
    for p in made:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
