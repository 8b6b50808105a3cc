#!/usr/bin/env bash
# Regenerates the numbers of the README's "Short packets" section: the
# short-packet blocks of `solve --blocklength 200` and of
# `simulate --blocklength 200 --rician-k-db 6`. The blocks do not depend on
# --trials (the design world is deterministic; the simulated world's
# channel-draw Monte Carlo draws its own packets), so `--fast` runs the
# simulation with 1e3 symbols per slot and gives the same blocks.
# `--check` (what .ci/run does) fails unless every generated line is in README.md.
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
printf '%s\n' "$out"
if [ "$CHECK" = 1 ]; then
  while IFS= read -r line; do
    grep -qxF "    $line" README.md || { echo "README.md lacks: $line" >&2; exit 1; }
  done <<<"$out"
  echo "README short-packet numbers: up to date"
fi
