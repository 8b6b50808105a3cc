#!/usr/bin/env bash
# Test of scripts/slurm on a REAL one-node Slurm cluster (README: "Running
# sweeps on a Slurm cluster"). As root: installs slurm-wlm and munge from
# Debian's packages when missing, starts munged, slurmctld and slurmd with
# their key, config, state, spool, logs and pid files in a fresh temp dir
# (nothing under /etc is read or written), waits for the node to be idle,
# submits a small sweep as a 4-task array plus the dependent merge through
# scripts/slurm/submit, compares the merged file with a local unsharded run
# (`uavsec compare`: identical data arrays), checks that a failing array
# cancels its merge, and stops the daemons it started (trap on EXIT, by their
# pid files). Every wait has a timeout. A second run starts a new cluster.
#
# Environment:
#   UAVSEC                 binary [target/release/uavsec, else target/debug/uavsec]
#   UAVSEC_SLURM_SWEEP     sweep arguments (word-split) [a 2x2 Eve grid, see below]
#   UAVSEC_SLURM_KEEP=1    keep the temp dir (it is always kept on failure)
#   UAVSEC_SLURM_PORT      first TCP port tried for slurmctld (slurmd: +1) [16817]
# Exit status: 0 pass, 1 failure (including a missing `sweep --shard`).
set -euo pipefail

repo=$(cd "$(dirname "$0")/../.." && pwd)
t0=$SECONDS
log() { echo "[slurm-test +$((SECONDS - t0))s] $*"; }
fail() { echo "slurm-test: FAIL: $*" >&2; exit 1; }

# in_background LIMIT OUTFILE CMD...: run CMD under `timeout LIMIT` in the
# background, output to OUTFILE, and wait for it; a signal to this script then
# interrupts the wait at once (the trap stops the child, see cleanup).
child=''
in_background() {
  local limit=$1 outfile=$2 status=0
  shift 2
  timeout "$limit" "$@" >"$outfile" 2>&1 </dev/null &
  child=$!
  wait "$child" || status=$?
  child=''
  return "$status"
}

# wait_until DESC SECONDS CMD...: poll CMD every 0.5 s until it succeeds.
wait_until() {
  local desc=$1 limit=$2 end=$((SECONDS + $2))
  shift 2
  until "$@" >/dev/null 2>&1; do
    [ "$SECONDS" -lt "$end" ] || fail "timed out after ${limit}s waiting for $desc"
    sleep 0.5
  done
}

[ "$(id -u)" -eq 0 ] || fail "must run as root (it installs packages and starts Slurm daemons)"

if [ -z "${UAVSEC:-}" ]; then
  UAVSEC=$repo/target/release/uavsec
  [ -x "$UAVSEC" ] || UAVSEC=$repo/target/debug/uavsec
fi
[ -x "$UAVSEC" ] || fail "no uavsec binary at '$UAVSEC' (cargo build --release, or set UAVSEC)"
UAVSEC=$(cd "$(dirname "$UAVSEC")" && pwd)/$(basename "$UAVSEC")
"$UAVSEC" sweep --help 2>/dev/null | grep -q -- '--shard' ||
  fail "$UAVSEC has no \`sweep --shard K/N\` (needed with \`merge\` and \`compare\`)"
export UAVSEC

# A 2 x 2 grid of Eve positions, two schemes, a short Monte Carlo.
if [ -n "${UAVSEC_SLURM_SWEEP:-}" ]; then
  read -r -a sweep_args <<<"$UAVSEC_SLURM_SWEEP"
else
  sweep_args=(--axis 'geometry.eve_xy_m.x=60,140' --axis 'geometry.eve_xy_m.y=-40,40'
    --scheme 'JTDORA,TDPC' --trials 2000 --slots 20)
fi

# --- the submit script's usage errors (no cluster needed): exit 2 ----------
submit=$repo/scripts/slurm/submit
expect_usage_error() {
  local status=0
  "$submit" "$@" >/dev/null 2>&1 </dev/null || status=$?
  [ "$status" -eq 2 ] || fail "submit $* exited $status, expected 2"
}
expect_usage_error --shards 0 --out /nonexistent/x -- --slots 20
expect_usage_error --shards 4 -- --slots 20
expect_usage_error --shards 4 --out /nonexistent/x --bogus
expect_usage_error --shards 4 --out /nonexistent/x --cpus-per-task two
expect_usage_error --shards 4 --out /nonexistent/x -- --shard 1/2
expect_usage_error --shards 4 --out /nonexistent/x --time '----'
expect_usage_error --shards 4 --out /nonexistent/x --time 99999999999999
expect_usage_error --shards 4 --out /nonexistent/x --mem lots
expect_usage_error --shards 100000 --out /nonexistent/x
"$submit" --help | grep -q -- '--dependency=afterok' || fail "submit --help"
if "$UAVSEC" sweep --help | grep -q -- '--dry-run'; then
  # Bad sweep arguments are refused before anything is queued.
  expect_usage_error --uavsec "$UAVSEC" --shards 4 --out /nonexistent/x -- --slots 0
  expect_usage_error --uavsec "$UAVSEC" --shards 4 --out /nonexistent/x -- --axis 'geometry.eve_xy_m.z=1,2'
fi
log "submit usage errors exit 2"

# --- packages ---------------------------------------------------------------
have_slurm() {
  local c
  for c in munged munge unmunge slurmctld slurmd sbatch sinfo squeue scancel; do
    command -v "$c" >/dev/null 2>&1 || return 1
  done
}
if ! have_slurm; then
  command -v apt-get >/dev/null 2>&1 || fail "Slurm is missing and there is no apt-get to install it"
  log "installing slurm-wlm and munge"
  export DEBIAN_FRONTEND=noninteractive
  # Packages must not start their daemons (this script starts its own):
  # a policy-rc.d that denies, only for the install, unless one exists.
  own_policy=0
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    own_policy=1
    trap 'rm -f /usr/sbin/policy-rc.d' EXIT # also if the install is interrupted
    printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
    chmod 755 /usr/sbin/policy-rc.d
  fi
  status=0
  { timeout 180 apt-get update -qq &&
    timeout 300 apt-get install -y -qq --no-install-recommends slurm-wlm munge; } </dev/null ||
    status=$?
  if [ "$own_policy" -eq 1 ]; then
    rm -f /usr/sbin/policy-rc.d
    trap - EXIT
  fi
  [ "$status" -eq 0 ] || fail "apt-get install slurm-wlm munge failed (status $status)"
  have_slurm || fail "slurm-wlm and munge installed, but a command is still missing"
fi
getent passwd munge >/dev/null || fail "no user 'munge' (the munge package creates it)"
log "$(slurmctld -V), $(munged -V 2>&1 | awk "{print \$1}")"

# --- the cluster, in a temp dir ----------------------------------------------
work=$(mktemp -d /tmp/uavsec-slurm.XXXXXX)
chmod 755 "$work" # munged (user munge) must reach its directory below
mkdir -p "$work"/{munge,state,spool,log,run,out}
chown munge:munge "$work/munge"
chmod 755 "$work/munge" # munged: the socket dir must be searchable by all
export SLURM_CONF=$work/slurm.conf

# stop_daemons NAME:PIDFILE...: SIGTERM each daemon NAME whose pid file holds
# a live pid of a process called NAME, wait up to 10 s for all, then SIGKILL.
stop_daemons() {
  local spec name file pid i pids=()
  for spec in "$@"; do
    name=${spec%%:*} file=${spec#*:}
    [ -s "$file" ] || continue
    pid=$(tr -dc 0-9 <"$file")
    [ -n "$pid" ] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ] || continue
    kill "$pid" 2>/dev/null && pids+=("$pid")
  done
  for ((i = 0; i < 100; i++)); do
    local alive=()
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive+=("$pid"); done
    pids=("${alive[@]}")
    [ "${#pids[@]}" -gt 0 ] || return 0
    sleep 0.1
  done
  echo "slurm-test: pids ${pids[*]} ignored SIGTERM for 10 s; SIGKILL" >&2
  kill -9 "${pids[@]}" 2>/dev/null || true
}
cleanup() {
  local status=$?
  trap - EXIT
  if [ -n "$child" ]; then kill "$child" 2>/dev/null || true; fi
  if [ -s "$work/run/slurmctld.pid" ]; then
    # Our private cluster's jobs only (SLURM_CONF points at it).
    timeout 10 scancel --full --quiet --user=root >/dev/null 2>&1 || true
    local i
    for ((i = 0; i < 20; i++)); do
      [ -z "$(timeout 5 squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  stop_daemons slurmd:"$work/run/slurmd.pid" slurmctld:"$work/run/slurmctld.pid" \
    munged:"$work/munge/munged.pid"
  if [ "$status" -ne 0 ]; then
    local f
    for f in "$work"/log/*.log "$work"/munge/munged.log "$work"/{out,resumed,bad}/logs/*.out; do
      [ -s "$f" ] || continue
      echo "---- $f (last lines)" >&2
      tail -n 15 "$f" >&2
    done
    echo "slurm-test: FAILED after $((SECONDS - t0))s; files kept in $work" >&2
  elif [ "${UAVSEC_SLURM_KEEP:-0}" = 1 ]; then
    echo "slurm-test: files kept in $work"
  else
    rm -rf "$work"
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# munged as user munge, with a fresh key (owner munge, mode 400).
head -c 1024 /dev/urandom >"$work/munge/munge.key"
chown munge:munge "$work/munge/munge.key"
chmod 400 "$work/munge/munge.key"
socket=$work/munge/munge.socket
runuser -u munge -- munged --key-file="$work/munge/munge.key" --socket="$socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed" </dev/null || fail "munged did not start"
wait_until "munged to answer" 20 bash -c 'munge -n -S "$1" | unmunge -S "$1"' _ "$socket"
log "munged up"

# Two free TCP ports (slurmctld, slurmd); nothing listening on them yet.
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
port=${UAVSEC_SLURM_PORT:-16817}
for ((i = 0; i < 50; i++)); do
  port_free "$port" && port_free "$((port + 1))" && break
  port=$((port + 2))
done
port_free "$port" && port_free "$((port + 1))" || fail "no two free TCP ports from ${UAVSEC_SLURM_PORT:-16817}"

host=$(hostname -s)
node=$(slurmd -C | head -n 1) # NodeName=HOST CPUs=.. Boards=.. ... RealMemory=..
[[ $node == "NodeName=$host "* ]] || fail "slurmd -C printed '$node'"
cpus=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$node")
cat >"$SLURM_CONF" <<CONF
# One-node test cluster of tests/slurm/run.sh
ClusterName=uavsec-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
SchedulerParameters=batch_sched_delay=0
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -f "$SLURM_CONF" </dev/null || fail "slurmctld did not start"
wait_until "slurmctld's pid file" 20 test -s "$work/run/slurmctld.pid"
slurmd -f "$SLURM_CONF" </dev/null || fail "slurmd did not start"
wait_until "slurmd's pid file" 20 test -s "$work/run/slurmd.pid"
node_idle() { [ "$(sinfo -h -N -n "$host" -o %t)" = idle ]; }
wait_until "sinfo to show $host idle" 60 node_idle
log "cluster up: node $host idle with $cpus CPUs, ports $port/$((port + 1))"

# --- the sweep through the project's scripts -------------------------------
cd "$work"
log "submit: 4-task array + merge: uavsec sweep ${sweep_args[*]}"
status=0
in_background 150 "$work/submit.out" "$submit" --partition test --time 00:05:00 \
  --cpus-per-task 1 --shards 4 --out "$work/out" --wait -- "${sweep_args[@]}" || status=$?
cat "$work/submit.out"
[ "$status" -eq 0 ] || fail "submit --wait exited $status"
grep -q '^array_job_id=[0-9][0-9]*$' "$work/submit.out" || fail "submit printed no array_job_id"
grep -q '^merge_job_id=[0-9][0-9]*$' "$work/submit.out" || fail "submit printed no merge_job_id"
for k in 0 1 2 3; do
  [ -s "$work/out/shard-$k.h5" ] || fail "no shard file shard-$k.h5"
done
[ -s "$work/out/merged.h5" ] || fail "no merged file"
log "array and merge done"

"$UAVSEC" sweep "${sweep_args[@]}" --quiet --output "$work/local.h5" </dev/null ||
  fail "local unsharded sweep failed"
"$UAVSEC" compare "$work/out/merged.h5" "$work/local.h5" ||
  fail "merged file from Slurm differs from the local unsharded run"
log "merged file == local unsharded run (uavsec compare)"
# ... and compare can tell: another seed gives exit 3.
"$UAVSEC" sweep "${sweep_args[@]}" --seed 7 --quiet --output "$work/other-seed.h5" </dev/null ||
  fail "local sweep with --seed 7 failed"
status=0
"$UAVSEC" compare "$work/out/merged.h5" "$work/other-seed.h5" >/dev/null || status=$?
[ "$status" -eq 3 ] || fail "uavsec compare of two seeds exited $status, expected 3"

# --- submit --resume: a rerun into a directory whose run was cut short ------
# (shard 2 lost, no merge yet): the kept shards are continued, shard 2 redone.
mkdir "$work/resumed"
cp "$work"/out/shard-{0,1,3}.h5 "$work/resumed/"
status=0
in_background 150 "$work/resume.out" "$submit" --partition test --time 00:05:00 \
  --cpus-per-task 1 --shards 4 --out "$work/resumed" --resume --wait -- "${sweep_args[@]}" ||
  status=$?
[ "$status" -eq 0 ] || { cat "$work/resume.out"; fail "submit --resume --wait exited $status"; }
grep -q 'continuing it (--resume)' "$work/resumed/logs/shard-0.out" || fail "shard 0 was not continued with --resume"
"$UAVSEC" compare "$work/resumed/merged.h5" "$work/local.h5" >/dev/null ||
  fail "the resumed submission's merged file differs from the local unsharded run"
log "submit --resume: merged file == local unsharded run"

# --- a failing array: the merge must not run ---------------------------------
status=0
in_background 60 "$work/bad.out" "$submit" --partition test --time 00:02:00 --shards 2 \
  --out "$work/bad" --no-check --wait -- --slots 0 || status=$?
[ "$status" -ne 0 ] || fail "submit --wait succeeded although every shard fails (--slots 0)"
[ "$status" -ne 124 ] || fail "submit --wait hung on a failing array"
[ ! -e "$work/bad/merged.h5" ] || fail "a merge ran after failed shards"
log "failing array: merge cancelled, submit --wait exited $status"

log "PASS"
