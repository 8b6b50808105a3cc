#!/usr/bin/env bash
# The merge step of a sharded uavsec sweep (queued by scripts/slurm/submit
# with --dependency=afterok on the array job):
#
#   sbatch --dependency=afterok:ARRAYJOB merge.sbatch OUTDIR N [MERGED]
#
# runs `$UAVSEC merge MERGED OUTDIR/shard-0.h5 ... OUTDIR/shard-(N-1).h5`
# (MERGED defaults to OUTDIR/merged.h5). `uavsec merge` checks that the
# shards come from one sweep and cover every point once.
#SBATCH --job-name=uavsec-merge
set -euo pipefail

die() { echo "merge.sbatch: $*" >&2; exit 2; }

[ $# -ge 2 ] && [ $# -le 3 ] || die "usage: sbatch merge.sbatch OUTDIR N [MERGED]"
outdir=$1
n=$2
merged=${3:-$outdir/merged.h5}
case $n in '' | *[!0-9]*) die "N must be a positive integer, got '$n'" ;; esac
[ "$n" -ge 1 ] || die "N must be >= 1, got $n"

uavsec=${UAVSEC:-uavsec}
command -v "$uavsec" >/dev/null 2>&1 || die "uavsec binary '$uavsec' not found (set UAVSEC)"

shards=()
for ((k = 0; k < n; k++)); do
  f="$outdir/shard-$k.h5"
  [ -f "$f" ] || die "missing shard $f"
  shards+=("$f")
done
echo "merge.sbatch: merging $n shards -> $merged"
exec "$uavsec" merge "$merged" "${shards[@]}"
