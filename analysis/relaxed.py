"""Figures of the paper's assumptions relaxed (issue 10), from uavsec sweep files.

Each takes a solver-only sweep (the analytic lines: `asr_analytic`, the
schedule's ASR in the point's simulated world, docs/hdf5-layout.md) and
optionally the same kind of sweep with `--trials` (Monte-Carlo points with 95 %
CIs). The Monte Carlo's unbiased estimate is of the *signed* ASR (the slot
rates before [.]^+), so each point is drawn beside its own analytic value
(`asr_signed_analytic`, a short bar), never only beside the clipped line.
"""
from __future__ import annotations

import h5py
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import MaxNLocator

from figcommon import SCHEME_STYLE, _axes, _names, _save, _scenario_attr

RICIAN = "channel.rician_k_db"
RESIDUAL = "bob.an_residual_db"
COHERENCE = "simulation.coherence_symbols"
TRUE_X, TRUE_Y = "geometry.eve_true_xy_m.x", "geometry.eve_true_xy_m.y"
RADIUS = "geometry.eve_uncertainty_m"


def _one_axis(g, axis: str, what: str) -> np.ndarray:
    if _axes(g) != [axis]:
        raise ValueError(f"{what} needs the one axis {axis}; the file has {_axes(g)}")
    return g[axis][()].astype(float)


def _valid(g) -> np.ndarray:
    return (g["done"][()] == 1) & (g["skipped"][()] == 0)


def _plot_x(v: np.ndarray, ref: np.ndarray | None = None) -> np.ndarray:
    """Where to draw axis values: an infinite value (the absent field: LoS, perfect
    cancellation) one spacing beyond the finite ones of `ref` (default `v`: the
    figure's main file), where its own tick goes."""
    r = v if ref is None else ref
    fin = r[np.isfinite(r)]
    x = v.copy()
    if fin.size and not np.all(np.isfinite(v)):
        span = (fin.max() - fin.min()) or 1.0
        gap = max(span / max(len(fin) - 1, 1), 0.12 * span)
        x[v == np.inf] = fin.max() + gap
        x[v == -np.inf] = fin.min() - gap
    return x


def _ticks(ax, v: np.ndarray, x: np.ndarray, inf_label: dict) -> None:
    """Finite ticks over the finite values, plus one labelled tick per infinite value."""
    fin = v[np.isfinite(v)]
    if fin.size == 0 or np.all(np.isfinite(v)):
        return
    t = [u for u in MaxNLocator(6).tick_values(fin.min(), fin.max()) if fin.min() <= u <= fin.max()]
    labels = [f"{u:g}" for u in t]
    for val, lab in inf_label.items():
        if np.any(v == val):
            t.append(float(x[v == val][0]))
            labels.append(lab)
    ax.set_xticks(t, labels)


def _mc_points(ax, h, axis: str, ref: np.ndarray) -> None:
    v = _one_axis(h, axis, "the Monte-Carlo file")
    if "asr_signed_empirical" not in h:
        raise ValueError("the Monte-Carlo file has no asr_signed_empirical (run the sweep with --trials)")
    x = _plot_x(v, ref)
    ok = _valid(h)
    for k, name in enumerate(_names(h["scheme"])):
        c = SCHEME_STYLE.get(name, {}).get("color")
        m, se = h["asr_signed_empirical"][:, k], h["asr_signed_stderr"][:, k]
        ax.errorbar(x[ok], m[ok], yerr=1.96 * se[ok], fmt="o", ms=3, color=c, capsize=3, lw=1)
        ax.plot(x[ok], h["asr_signed_analytic"][:, k][ok], "_", ms=12, mew=1.5, color="k")


def fig_asr_vs_axis(f: h5py.File, out: str, axis: str, name: str, xlabel: str, title: str,
                    mc: h5py.File | None = None, log: bool = False, inf_label: dict | None = None) -> str:
    """ASR of every scheme against one axis: analytic lines, Monte-Carlo points."""
    g = f["sweep"]
    v = _one_axis(g, axis, name)
    x = _plot_x(v)
    ok = _valid(g)
    names = _names(g["scheme"])
    a = g["asr_analytic"][()]
    fig, ax = plt.subplots(figsize=(7, 4.4))
    fin = np.isfinite(v) & ok
    for k, n in enumerate(names):
        st = SCHEME_STYLE.get(n, {})
        ax.plot(x[fin], a[fin, k], "-", color=st.get("color"), label=f"{n} (analytic)")
        inf = ~np.isfinite(v) & ok
        ax.plot(x[inf], a[inf, k], st.get("marker", "o"), color=st.get("color"), ms=7, mfc="none")
    if mc is not None:
        _mc_points(ax, mc["sweep"], axis, v)
        ax.plot([], [], "o", color="gray", ms=3, label="Monte Carlo, signed ASR, 95 % CI")
        ax.plot([], [], "_", color="k", ms=12, mew=1.5, label="its analytic value (signed)")
    if log:
        ax.set_xscale("log")
    _ticks(ax, v, x, inf_label or {})
    ax.set_xlabel(xlabel)
    ax.set_ylabel("ASR (bit/s/Hz)")
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return _save(fig, out, name)


def crossing(v: np.ndarray, a: np.ndarray, b: np.ndarray) -> float | None:
    """The first axis value (linear interpolation, finite values) where a - b turns negative."""
    fin = np.isfinite(v)
    v, d = v[fin], (a - b)[fin]
    for i in range(1, len(v)):
        if d[i - 1] >= 0 > d[i]:
            return float(v[i - 1] + (v[i] - v[i - 1]) * d[i - 1] / (d[i - 1] - d[i]))
    return None


def fig_asr_vs_rician(f: h5py.File, out: str, mc: h5py.File | None = None) -> str:
    """ASR of every scheme against the Rician K-factor (inf = pure LoS, the paper)."""
    return fig_asr_vs_axis(f, out, RICIAN, "asr_vs_rician_k.png", "Rician K-factor (dB)",
                           "ASR under Rician block fading on the air-to-ground links (designs: ideal LoS model)",
                           mc=mc, inf_label={np.inf: "LoS"})


def fig_asr_vs_residual(f: h5py.File, out: str, mc: h5py.File | None = None) -> str:
    """ASR of every scheme against Bob's residual AN (-inf dB = perfect cancellation)."""
    g = f["sweep"]
    v = _one_axis(g, RESIDUAL, "asr_vs_an_residual.png")
    names = _names(g["scheme"])
    title = "ASR against the AN power Bob's cancellation leaves (designs: perfect cancellation)"
    if "JTDORA" in names and "TDPC" in names:
        a = g["asr_analytic"][()]
        c = crossing(v, a[:, names.index("JTDORA")], a[:, names.index("TDPC")])
        if c is not None:
            title += f"\nJTDORA falls below TDPC at a residual of {c:.1f} dB"
    return fig_asr_vs_axis(f, out, RESIDUAL, "asr_vs_an_residual.png",
                           "residual AN at Bob (dB of the forwarded AN power)", title, mc=mc,
                           inf_label={-np.inf: "perfect"})


def fig_asr_vs_coherence(f: h5py.File, out: str, mc: h5py.File | None = None) -> str:
    """ASR against the coherence block length (with bob.an_cancellation = "estimated":
    Bob's least-squares AN estimate improves with the block)."""
    toml = f["sweep"].attrs.get("scenario_toml", "")
    mode = "estimated" if 'an_cancellation = "estimated"' in toml else "perfect"
    return fig_asr_vs_axis(f, out, COHERENCE, "asr_vs_coherence.png", "coherence block (symbols)",
                           f"ASR against the coherence block length, {mode} AN cancellation", mc=mc, log=True)


def _true_xy(g, nominal) -> tuple[np.ndarray, np.ndarray]:
    """Eve's true x and y at every point of a sweep over eve_true_xy_m components
    (an absent component is the designed Eve's), shaped like the grid."""
    axes = _axes(g)
    shape = tuple(len(g[a][()]) for a in axes)
    xy = []
    for comp, default in [(TRUE_X, nominal[0]), (TRUE_Y, nominal[1])]:
        if comp in axes:
            i = axes.index(comp)
            v = g[comp][()].reshape([-1 if j == i else 1 for j in range(len(axes))])
            xy.append(np.broadcast_to(v, shape).astype(float))
        else:
            xy.append(np.full(shape, float(default)))
    if any(a not in (TRUE_X, TRUE_Y) for a in axes):
        raise ValueError(f"the Eve-offset files need axes among {TRUE_X}, {TRUE_Y}; a file has {axes}")
    return xy[0], xy[1]


def worst_over_circles(f: h5py.File, radii: np.ndarray, width: float):
    """For each scheme, the minimum `asr_analytic` over the grid points whose true
    Eve is within width/2 of distance r from the designed Eve, and where it is."""
    g = f["sweep"]
    nominal = _scenario_attr(f, "geometry.eve_xy_m", [100.0, 0.0])
    x, y = _true_xy(g, nominal)
    d = np.hypot(x - nominal[0], y - nominal[1])
    a, ok = g["asr_analytic"][()], _valid(g)
    worst = np.full((len(radii), a.shape[-1]), np.nan)
    where = np.full((len(radii), 2), np.nan)
    for i, r in enumerate(radii):
        m = ok & (np.abs(d - r) <= width / 2)
        if m.any():
            worst[i] = a[m].min(axis=0)
            j = np.argmin(a[m][:, 0])
            where[i] = x[m][j], y[m][j]
    return worst, where


def fig_eve_offset(f: h5py.File, bound: h5py.File, out: str, mc: h5py.File | None = None) -> str:
    """ASR when Eve is at distance r from where the design put her (worst direction over
    a 2-D grid of her true position), with the worst-case bound over the disk of radius r."""
    g = f["sweep"]
    nominal = _scenario_attr(f, "geometry.eve_xy_m", [100.0, 0.0])
    step = min(float(np.min(np.diff(g[a][()]))) for a in _axes(g) if len(g[a][()]) > 1)
    b = bound["sweep"]
    rb = _one_axis(b, RADIUS, "the worst-case bound")
    radii = np.arange(0.0, rb.max() + step / 2, step)
    worst, where = worst_over_circles(f, radii, step)
    names = _names(g["scheme"])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw=dict(width_ratios=[1.3, 1]))
    for k, n in enumerate(names):
        c = SCHEME_STYLE.get(n, {}).get("color")
        ax1.plot(radii, worst[:, k], "-", color=c, label=f"{n}, Eve at distance r (worst direction)")
    for k, n in enumerate(_names(b["scheme"])):
        c = SCHEME_STYLE.get(n, {}).get("color")
        ax1.plot(rb, b["asr_worst_case"][:, k], "--", color=c, lw=1, label=f"{n}, worst-case bound (disk r)")
    if mc is not None:
        h = mc["sweep"]
        x, y = _true_xy(h, _scenario_attr(mc, "geometry.eve_xy_m", nominal))
        r = np.hypot(x - nominal[0], y - nominal[1]).ravel()
        ok = _valid(h).ravel()
        for k, n in enumerate(_names(h["scheme"])):
            c = SCHEME_STYLE.get(n, {}).get("color")
            m = h["asr_signed_empirical"][()][..., k].ravel()
            se = h["asr_signed_stderr"][()][..., k].ravel()
            ax1.errorbar(r[ok], m[ok], yerr=1.96 * se[ok], fmt="o", ms=3, color=c, capsize=3, lw=1)
            ax1.plot(r[ok], h["asr_signed_analytic"][()][..., k].ravel()[ok], "_", ms=12, mew=1.5, color="k")
        ax1.plot([], [], "o", color="gray", ms=3, label="Monte Carlo (signed), 95 % CI; bar: its analytic value")
    ax1.set_xlabel("distance r of Eve's true position from the designed one (m)")
    ax1.set_ylabel("ASR (bit/s/Hz)")
    ax1.set_title("Eve not where the design put her (designs for the nominal Eve)", fontsize=9)
    ax1.grid(True, alpha=0.3)
    ax1.legend(fontsize=6)
    _offset_map(ax2, fig, f, names, where, radii)
    return _save(fig, out, "eve_offset.png")


def _offset_map(ax, fig, f: h5py.File, names: list[str], where: np.ndarray, radii: np.ndarray) -> None:
    """JTDORA's loss asr_ideal - asr_analytic over Eve's true position, with its trajectory."""
    g = f["sweep"]
    axes = _axes(g)
    if sorted(axes) != sorted([TRUE_X, TRUE_Y]):
        ax.set_axis_off()
        return
    k = names.index("JTDORA") if "JTDORA" in names else 0
    loss = (g["asr_ideal"][()] - g["asr_analytic"][()])[..., k].astype(float)
    loss[~_valid(g)] = np.nan
    if axes[0] != TRUE_X:
        loss = loss.T
    xs, ys = g[TRUE_X][()], g[TRUE_Y][()]
    span = float(np.nanmax(np.abs(loss))) or 1.0
    im = ax.pcolormesh(xs, ys, loss.T, shading="nearest", cmap="RdBu_r", vmin=-span, vmax=span)
    fig.colorbar(im, ax=ax, label="bit/s/Hz")
    first = np.unravel_index(np.argmax(_valid(g)), _valid(g).shape)
    tx, ty = g["x"][first + (k,)], g["y"][first + (k,)]
    ax.plot(tx, ty, "-", color="k", lw=3.0)
    ax.plot(tx, ty, "-", color="w", lw=1.5, label=f"{names[k]} trajectory")
    bob = _scenario_attr(f, "geometry.bob_xy_m", [0.0, 0.0])
    eve = _scenario_attr(f, "geometry.eve_xy_m", [100.0, 0.0])
    ax.plot(*bob, "^", ms=9, mfc="w", mec="k", label="Bob")
    ax.plot(*eve, "X", ms=10, mfc="w", mec="k", label="designed Eve")
    ax.plot(where[:, 0], where[:, 1], ".", color="c", ms=4, label="worst point at each r")
    ax.set_xlim(xs.min(), xs.max())
    ax.set_ylim(ys.min(), ys.max())
    ax.set_aspect("equal")
    ax.set_xlabel("Eve's true x (m)")
    ax.set_ylabel("Eve's true y (m)")
    ax.set_title(f"{names[k]}: designed - realised ASR (> 0: a loss)", fontsize=9)
    ax.legend(fontsize=6, loc="lower left")
