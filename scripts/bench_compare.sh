#!/usr/bin/env bash
# Same-run benchmark comparison against an older commit (BENCHMARKS.md,
# "Issue 9"): builds the criterion benches `montecarlo`, `solver` and
# `rng_floor` of OLD (in a git worktree under target/) and of the working tree,
# then runs them interleaved, old then new, ROUNDS times, so that both see the
# same machine state. Prints every bench id's median per run and the ratio of
# the medians of new to old (smallest over rounds), and the one-thread
# simulator's cost per symbol against the raw normal-drawing floor.
#
# usage: scripts/bench_compare.sh OLD_COMMIT [ROUNDS] [FILTER]
set -euo pipefail
old=${1:?usage: scripts/bench_compare.sh OLD_COMMIT [ROUNDS] [FILTER]}
rounds=${2:-2}
filter=${3:-}
root=$(git rev-parse --show-toplevel)
cd "$root"
oldrev=$(git rev-parse --short "$old")
wt="$root/target/bench-old-$oldrev"
if [ ! -d "$wt" ]; then
    git worktree add --detach "$wt" "$oldrev" >/dev/null
fi
benches=(montecarlo solver rng_floor)
# The bench executables of the tree in $1, as "name path" lines.
executables() {
    (cd "$1" && cargo bench --no-run "${benches[@]/#/--bench=}" 2>&1) |
        sed -n 's/.*Executable benches\/\([a-z_]*\)\.rs (\(.*\))/\1 \2/p' |
        while read -r name path; do case $path in /*) echo "$name $path" ;; *) echo "$name $1/$path" ;; esac; done
}
declare -A bin_old bin_new
while read -r n p; do bin_old[$n]=$p; done < <(CARGO_TARGET_DIR="$wt/target" executables "$wt")
while read -r n p; do bin_new[$n]=$p; done < <(executables "$root")
out=$(mktemp -d)
for r in $(seq 1 "$rounds"); do
    for b in "${benches[@]}"; do
        for side in old new; do
            if [ $side = old ]; then exe=${bin_old[$b]}; else exe=${bin_new[$b]}; fi
            echo "round $r: $b ($side)" >&2
            CRITERION_HOME="$out/criterion-$side" "$exe" --bench --noplot $filter \
                >"$out/$side-$b-$r.txt" 2>/dev/null
        done
    done
done
python3 - "$out" "$rounds" <<'PY'
import re, sys, glob, collections
out, rounds = sys.argv[1], int(sys.argv[2])
unit = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}
med = collections.defaultdict(list)   # (side, id) -> medians (s)
for f in sorted(glob.glob(f"{out}/*-*-*.txt")):
    side = f.split("/")[-1].split("-")[0]
    name = None
    for line in open(f):
        m = re.match(r"^(\S.*?)\s+time:\s+\[(\S+) (\S+) (\S+) (\S+) (\S+) (\S+)\]", line)
        if m:
            name = m.group(1)
        elif re.match(r"^\S", line) and "time:" not in line:
            name = line.strip()
            continue
        m2 = re.search(r"time:\s+\[\S+ \S+ (\S+) (\S+) \S+ \S+\]", line)
        if m2 and name:
            med[(side, name)].append(float(m2.group(1)) * unit[m2.group(2)])
ids = sorted({i for (_, i) in med})
print(f"{'bench id':<58} {'old (s)':>12} {'new (s)':>12} {'new/old':>8}")
for i in ids:
    o, n = med.get(("old", i)), med.get(("new", i))
    if not o or not n:
        continue
    print(f"{i:<58} {min(o):>12.4e} {min(n):>12.4e} {min(n)/min(o):>8.3f}")
    print(f"{'':<58} {' '.join(f'{x:.4e}' for x in o)} | {' '.join(f'{x:.4e}' for x in n)}")
sym = 8 * 250_000
for side in ("old", "new"):
    sim = med.get((side, "montecarlo/both_eves_gaussian_1_thread"))
    floor = [v for (s, i), v in med.items() if s == side and i.startswith("rng_floor/")]
    if sim and floor:
        fl = min(min(v) for v in floor) / 2_000_000
        print(f"{side}: one-thread simulator {min(sim)/sym*1e9:.1f} ns/symbol, floor {fl*1e9:.1f} ns/symbol, ratio {min(sim)/sym/fl:.2f}")
PY
echo "raw criterion output: $out" >&2
