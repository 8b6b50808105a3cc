#!/usr/bin/env python3
"""Markdown tables of the README's "Short packets" section from uavsec JSON.

    fbl_tables.py design  N1.json N2.json ...   # solve --scheme JTDORA,TDPC,FJTDORA --blocklength N --json
    fbl_tables.py fading  N1.json N2.json ...   # simulate ... --blocklength N --rician-k-db 6 --json

Used by scripts/readme_fbl.sh; every number is read from the files, none typed in.
`design` exits 1 if FJTDORA's AST is below JTDORA's at any n (issue 19)."""
import json
import sys

SCHEMES = ["JTDORA", "TDPC", "FJTDORA"]


def load(paths):
    out = []
    for p in paths:
        with open(p) as f:
            d = json.load(f)
        out.append((d["fbl"]["blocklength"], {s["name"]: s for s in d["schemes"]}))
    return sorted(out, key=lambda t: t[0])


def gain(f, j):
    return f"{100.0 * (f / j - 1.0):+.1f} %" if j > 0 else "n/a (JTDORA sends nothing)"


def design(paths):
    rows = load(paths)
    print("| n | JTDORA AST (ASR) | TDPC AST (ASR) | FJTDORA AST (ASR) | FJTDORA / JTDORA | silent slots J / T / F |")
    print("|---|---|---|---|---|---|")
    ok, gains = True, {}
    for n, s in rows:
        cells = [f"{s[k]['ast']:.4f} ({s[k]['asr']:.4f})" for k in SCHEMES]
        g = gain(s["FJTDORA"]["ast"], s["JTDORA"]["ast"])
        gains[n] = g
        ok &= s["FJTDORA"]["ast"] >= s["JTDORA"]["ast"]
        sil = " / ".join(str(s[k]["silent_slots"]) for k in SCHEMES)
        print(f"| {n} | " + " | ".join(cells) + f" | {g} | {sil} |")
    print()
    print("FJTDORA's AST gain over JTDORA: " + ", ".join(f"**{gains[n]} at n = {n}**" for n in (100, 1000) if n in gains)
          + ".")
    if not ok:
        print("FJTDORA's AST is below JTDORA's at some n", file=sys.stderr)
        return 1
    return 0


def pm(s, key, fmt):
    v, se = s.get(key), s.get(key + "_stderr")
    if v is None:
        return "- (no slot sends)"
    return fmt.format(v) + ("" if se is None else " +- " + fmt.format(1.96 * se))


def fading(paths):
    print("| n | method | scheme | designed AST | AST | BLER Bob | AIL Eve | AIL joint Eve | silent |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n, s in load(paths):
        for k in SCHEMES:
            x = s[k]
            how = "quadrature" if x["fbl_method"] != "monte-carlo" else "Monte Carlo"
            print(f"| {n} | {how} | {k} | {x['ast_ideal']:.4f} | {pm(x, 'ast', '{:.4f}')} | {pm(x, 'bler_bob', '{:.4f}')} "
                  f"| {pm(x, 'ail', '{:.4f}')} | {pm(x, 'ail_joint_eve', '{:.4f}')} | {x['silent_slots']} |")
    return 0


if __name__ == "__main__":
    sys.exit({"design": design, "fading": fading}[sys.argv[1]](sys.argv[2:]))
