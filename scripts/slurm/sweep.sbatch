#!/usr/bin/env bash
# One shard of a uavsec sweep, as one task of a Slurm array job.
#
#   sbatch --array=0-$((N-1)) [sbatch options] sweep.sbatch OUTDIR [SWEEP ARGS...]
#
# Task K of an N-task array (K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN,
# N = SLURM_ARRAY_TASK_COUNT; the array must be contiguous with step 1) runs
#   $UAVSEC sweep SWEEP_ARGS... --shard K/N --output OUTDIR/shard-K.h5
# The binary is $UAVSEC (an absolute path; `submit` sets it), else `uavsec`
# from PATH. The sweep runs --threads C with C = the task's CPUs
# (SLURM_CPUS_PER_TASK, else SLURM_CPUS_ON_NODE), unless the sweep arguments
# set --threads themselves.
# A shard file that already exists (a requeued task, or `submit --resume`
# after a killed run) is continued with `uavsec sweep --resume`, which redoes
# only the points it lacks; a binary without --resume leaves the file as it
# is. Either way `uavsec merge` refuses shards of a different sweep.
# Usually started by scripts/slurm/submit, which also queues the merge.
#SBATCH --job-name=uavsec-sweep
set -euo pipefail

die() { echo "sweep.sbatch: $*" >&2; exit 2; }

[ $# -ge 1 ] || die "usage: sbatch --array=0-(N-1) sweep.sbatch OUTDIR [SWEEP ARGS...]"
outdir=$1
shift
[ -d "$outdir" ] || die "OUTDIR '$outdir' is not a directory"

[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "not an array task (submit with sbatch --array=0-(N-1))"
[ -n "${SLURM_ARRAY_TASK_COUNT:-}" ] || die "SLURM_ARRAY_TASK_COUNT unset (Slurm >= 17.11 sets it)"
min=${SLURM_ARRAY_TASK_MIN:-0}
max=${SLURM_ARRAY_TASK_MAX:-$((min + SLURM_ARRAY_TASK_COUNT - 1))}
count=$SLURM_ARRAY_TASK_COUNT
[ $((max - min + 1)) -eq "$count" ] ||
  die "array $min-$max has $count tasks: use a contiguous array with step 1 (--array=0-$((count - 1)))"
shard=$((SLURM_ARRAY_TASK_ID - min))

uavsec=${UAVSEC:-uavsec}
command -v "$uavsec" >/dev/null 2>&1 || die "uavsec binary '$uavsec' not found (set UAVSEC)"

help=$("$uavsec" sweep --help 2>/dev/null) || die "'$uavsec sweep --help' failed"

# Threads: the CPUs Slurm gave this task (-c, else all of the allocation on
# this node), unless the sweep arguments set --threads.
cpus=${SLURM_CPUS_PER_TASK:-${SLURM_CPUS_ON_NODE:-}}
threads=()
if [ -n "$cpus" ]; then
  [ "$cpus" -le 1024 ] || cpus=1024 # the range of sweep --threads
  export RAYON_NUM_THREADS=$cpus
  user_threads=0
  for a in "$@"; do
    case $a in --threads | --threads=*) user_threads=1 ;; esac
  done
  if [ "$user_threads" -eq 0 ] && grep -q -- '--threads' <<<"$help"; then
    threads=(--threads "$cpus")
  fi
fi

out="$outdir/shard-$shard.h5"
resume=()
if [ -e "$out" ]; then
  if grep -q -- '--resume' <<<"$help"; then
    echo "sweep.sbatch: $out exists; continuing it (--resume)"
    resume=(--resume)
  else
    echo "sweep.sbatch: $out exists and this uavsec has no --resume; left as it is"
    exit 0
  fi
fi
echo "sweep.sbatch: shard $shard/$count of job ${SLURM_ARRAY_JOB_ID:-?} on $(hostname -s) -> $out"
quiet=(--quiet) # no progress bar in a log file; clap refuses a repeated flag
for a in "$@"; do
  if [ "$a" = --quiet ]; then quiet=(); fi
done
cmd=("$uavsec" sweep "$@" "${quiet[@]}" "${threads[@]}" "${resume[@]}" --shard "$shard/$count" --output "$out")
echo "sweep.sbatch: $(printf '%q ' "${cmd[@]}")"
exec "${cmd[@]}"
