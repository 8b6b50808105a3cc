"""The security-gap figure (docs/security-gap.md): BLER and secret-bit BER of one
5G NR LDPC packet code against SINR on the constant-SINR AWGN test channel, with
the reliability threshold (BLER <= eps), the security threshold (BER >= 0.5 -
delta_s), the gap between them, and the designed slots of JTDORA that use this
code marked at their Bob and Eve SINRs.

    gap.json:  `uavsec security-gap --blocklength 256 --from-slot --output gap.json`

Usage: python3 analysis/coded.py gap.json --out docs/figures/   (writes security_gap.png)
Exit 2 naming the file when it is not a security-gap report.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NAME = "security_gap.png"
KEYS = ("settings", "points", "reliability_threshold_db", "security_threshold_db", "designed_slots")


def load_report(path: str) -> dict:
    """The report of `uavsec security-gap --output F.json`; ValueError naming what is missing."""
    with open(path, encoding="utf-8") as fh:
        try:
            rep = json.load(fh)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not JSON ({e})") from None
    missing = [k for k in KEYS if not isinstance(rep, dict) or k not in rep]
    if missing:
        raise ValueError(f"{path}: not a security-gap report (missing {', '.join(missing)})")
    if not rep["points"]:
        raise ValueError(f"{path}: the report has no SINR point")
    return rep


def fig_security_gap(rep: dict, out: str) -> str:
    """BLER (log) and secret-bit BER against SINR, thresholds and designed slots marked."""
    s, c = rep["settings"], rep["settings"]["code"]
    p = rep["points"]
    x = np.array([q["sinr_db"] for q in p])
    bler = np.array([q["bler"] for q in p])
    blo, bhi = np.array([q["bler_ci95"] for q in p]).T
    ber = np.array([q["ber"] for q in p])
    elo, ehi = np.array([q["ber_ci95"] for q in p]).T
    eps, target = s["epsilon"], 0.5 - s["delta_s"]
    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    floor = 0.3 / max(q["packets"] for q in p)
    shown = np.where(bler > 0, bler, np.nan)
    ax.semilogy(x, shown, "o-", color="C0", ms=3, label="BLER (95 % Wilson)")
    ax.fill_between(x, np.maximum(blo, floor), bhi, color="C0", alpha=0.2, lw=0)
    ax.semilogy(x, np.where(ber > 0, ber, np.nan), "s-", color="C3", ms=3, label="BER on the secret bits (95 %)")
    ax.fill_between(x, np.maximum(elo, floor), np.maximum(ehi, floor), color="C3", alpha=0.2, lw=0)
    ax.axhline(eps, color="C0", ls=":", lw=1)
    ax.axhline(target, color="C3", ls=":", lw=1)
    rel, sec, gap = rep["reliability_threshold_db"], rep["security_threshold_db"], rep.get("security_gap_db")
    if rel is not None:
        ax.axvline(rel, color="C0", ls="--", lw=1)
        ax.annotate(f"reliability {rel:.2f} dB", (rel, eps), xytext=(4, 6), textcoords="offset points",
                    fontsize=7, color="C0")
    if sec is not None:
        ax.axvline(sec, color="C3", ls="--", lw=1)
        ax.annotate(f"security {sec:.2f} dB", (sec, target), xytext=(4, -12), textcoords="offset points",
                    fontsize=7, color="C3")
    if rel is not None and sec is not None:
        y = 3 * floor
        ax.annotate("", (sec, y), (rel, y), arrowprops=dict(arrowstyle="<->", color="k", lw=0.8))
        ax.text((rel + sec) / 2, y * 1.4, f"gap {gap:.2f} dB", ha="center", fontsize=7)
    same = [d for d in rep["designed_slots"] if d["same_code"]]
    top = 0.6
    for k, d in enumerate(same):
        lab_b = "designed slots: Bob" if k == 0 else None
        lab_e = "designed slots: Eve" if k == 0 else None
        ax.plot([d["sinr_bob_db"]], [top], "v", color="C2", ms=6, label=lab_b)
        ax.plot([d["sinr_eve_db"]], [top], "^", color="C1", ms=6, label=lab_e)
    ax.set_ylim(floor, 1.0)
    marks = [v for d in same for v in (d["sinr_bob_db"], d["sinr_eve_db"])]
    ax.set_xlim(min([x[0], *marks]) - 0.5, max([x[-1], *marks]) + 0.5)
    ax.set_xlabel("SINR (dB), constant-SINR AWGN test channel")
    ax.set_ylabel("error rate")
    src = "JTDORA's typical slot" if rep.get("typical_slot") is not None else "--mcs"
    ax.set_title(f"5G NR LDPC MCS {c['mcs_index']} (Q_m {c['qm']}, R = {c['code_rate_x1024']:g}/1024), "
                 f"n = {c['blocklength']}, K = {c['info_bits']}, S = {c['secret_bits']} ({src})\n"
                 f"AWGN test channel; eps = {eps:g}, delta_s = {s['delta_s']:g}; markers: designed slots with this code", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    path = os.path.join(out, NAME)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("report", help="JSON file from `uavsec security-gap --output F.json`")
    ap.add_argument("--out", default="figures", help="output directory for the PNG")
    a = ap.parse_args(argv)
    try:
        rep = load_report(a.report)
    except (OSError, ValueError) as e:
        print(f"coded.py: {a.report}: {e}" if str(a.report) not in str(e) else f"coded.py: {e}",
              file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    print(fig_security_gap(rep, a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
