#!/usr/bin/env bash
# Regenerates the numbers of the README's "Short packets" section: the
# short-packet blocks of `solve --blocklength 200` and of
# `simulate --blocklength 200 --rician-k-db 6`. The blocks do not depend on
# --trials (the design world is deterministic; the simulated world's
# channel-draw Monte Carlo draws its own packets), so `--fast` runs the
# simulation with 1e3 symbols per slot and gives the same blocks.
# Then the two Markdown tables (scripts/fbl_tables.py): AST against n in the
# design world for JTDORA, TDPC and FJTDORA (`solve --blocklength N --json`),
# and the same designs under Rician K = 6 dB (`simulate --blocklength N
# --rician-k-db 6 --json`), n = 50, 100, 200, 500, 1000, 1e4.
# `--check` (what .ci/run does) fails unless every generated line is in
# README.md (the blocks indented by four spaces, the table lines as they are).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${UAVSEC:-target/debug/uavsec}"
TRIALS=1e5
CHECK=0
for a in "$@"; do
  case "$a" in
    --fast) TRIALS=1e3 ;;
    --check) CHECK=1 ;;
    *) echo "usage: $0 [--fast] [--check]" >&2; exit 2 ;;
  esac
done
block() { sed -n '/^short packets:/,/^$/p' | sed '/^$/d'; }
out=$(
  "$BIN" solve --scheme all --blocklength 200 | block
  "$BIN" simulate --scheme all --blocklength 200 --rician-k-db 6 --trials "$TRIALS" --quiet | block
)
NS="50 100 200 500 1000 10000"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The runs at n = 50 and 100 (quadrature, about 25 s each) go two at a time;
# the others take a few seconds together.
pids=()
for n in $NS; do
  "$BIN" solve --scheme JTDORA,TDPC,FJTDORA --blocklength "$n" --json >"$tmp/design_$n.json"
  "$BIN" simulate --scheme JTDORA,TDPC,FJTDORA --blocklength "$n" --rician-k-db 6 --trials "$TRIALS" \
    --quiet --json >"$tmp/fading_$n.json" &
  pids+=($!)
  if [ "${#pids[@]}" -ge 2 ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
for p in "${pids[@]}"; do wait "$p"; done
python3 scripts/fbl_tables.py design "$tmp"/design_*.json >"$tmp/design.md"
python3 scripts/fbl_tables.py fading "$tmp"/fading_*.json >"$tmp/fading.md"
tables=$(cat "$tmp/design.md"; echo; cat "$tmp/fading.md")
printf '%s\n' "$out"
echo
printf '%s\n' "$tables"
if [ "$CHECK" = 1 ]; then
  while IFS= read -r line; do
    grep -qxF "    $line" README.md || { echo "README.md lacks: $line" >&2; exit 1; }
  done <<<"$out"
  while IFS= read -r line; do
    [ -z "$line" ] && continue
    grep -qxF "$line" README.md || { echo "README.md lacks: $line" >&2; exit 1; }
  done <<<"$tables"
  echo "README short-packet numbers: up to date"
fi
