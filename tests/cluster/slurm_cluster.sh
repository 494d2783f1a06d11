#!/usr/bin/env bash
# A single-node Slurm cluster on this machine for as long as COMMAND runs:
#
#   tests/cluster/slurm_cluster.sh COMMAND [ARG]...
#
# munged, slurmctld and slurmd start from a generated slurm.conf in a fresh temporary folder
# (SLURM_CONF points at it; the munge key, socket, state, spool and logs are in it too, and the
# ports are free ones), so nothing of the machine's own Slurm or munge is used or touched. The
# node is `hostname -s` with CPUs=2 and MaxArraySize=4 (small, so campaigns are split into
# several arrays; SLURM_CLUSTER_MAX_ARRAY_SIZE sets another, SLURM_CLUSTER_EXTRA_CONF adds
# lines). COMMAND runs with SLURM_CONF
# exported, within SLURM_CLUSTER_LIMIT_S seconds (900); its exit code is this script's.
# On the way out (also on failure or a signal) every job is cancelled and every process this
# cluster started is stopped by its pid: the daemons from their pid files, and any job process
# left (found by SLURM_CONF=<this cluster's conf> in its environment). The folder is removed.
#
# Needs root (slurmd runs jobs as their users): exits 77 (ctest: skipped) otherwise. The
# packages come from scripts/install-deps.sh (slurm-wlm, munge); nothing is installed here.
set -uo pipefail

if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: a Slurm test cluster needs root (it starts munged, slurmctld and slurmd); not run"
  exit 77
fi
if [ $# -eq 0 ]; then
  echo "usage: $0 COMMAND [ARG]..." >&2
  exit 2
fi
for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "FAIL: '$tool' is not installed (scripts/install-deps.sh installs slurm-wlm and munge)"
    exit 1
  fi
done

# A pid from a pid file, if it names a live process.
pid_of() {
  local p
  p=$(cat "$1" 2>/dev/null) || return 1
  [[ "$p" =~ ^[0-9]+$ ]] && kill -0 "$p" 2>/dev/null && echo "$p"
}

# Stop the processes $@ (pids): SIGTERM, up to 10 s, then SIGKILL.
stop_pids() {
  local p i alive
  for p in "$@"; do kill -TERM "$p" 2>/dev/null; done
  for i in $(seq 100); do
    alive=0
    for p in "$@"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ "$alive" -eq 0 ] && return 0
    sleep 0.1
  done
  for p in "$@"; do kill -KILL "$p" 2>/dev/null; done
}

# Processes whose environment holds the cluster's SLURM_CONF $1 (jobs and their steps).
cluster_pids() {
  local d pid
  for d in /proc/[0-9]*; do
    pid=${d#/proc/}
    [ "$pid" = "$$" ] && continue
    if { tr '\0' '\n' < "$d/environ"; } 2>/dev/null | grep -qxF "SLURM_CONF=$1"; then
      echo "$pid"
    fi
  done
}

# Cancel every job of the cluster in folder $1 and stop everything it started; remove $1.
stop_cluster() {
  local dir=$1 conf=$1/slurm.conf p f
  # This shell's own children (the scan below) must not carry SLURM_CONF.
  export -n SLURM_CONF 2>/dev/null
  if [ -n "$(pid_of "$dir/slurmctld.pid")" ]; then
    SLURM_CONF=$conf scancel --user="$(id -un)" 2>/dev/null
    for _ in $(seq 100); do
      [ -z "$(SLURM_CONF=$conf squeue -h 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  local daemons=()
  for f in slurmd slurmctld; do
    p=$(pid_of "$dir/$f.pid") && daemons+=("$p")
  done
  [ ${#daemons[@]} -gt 0 ] && stop_pids "${daemons[@]}"
  local left
  mapfile -t left < <(cluster_pids "$conf")
  if [ ${#left[@]} -gt 0 ]; then
    echo "slurm_cluster: stopping ${#left[@]} job process(es) left: ${left[*]}"
    stop_pids "${left[@]}"
  fi
  p=$(pid_of "$dir/munge/munged.pid") && stop_pids "$p"
  rm -rf "$dir"
}

# The watchdog (started below, in its own session): when the script $3 is gone without
# cleaning up (SIGKILL, e.g. a test timeout), it stops the cluster in $2.
if [ "${1:-}" = "--watch" ]; then
  while kill -0 "$3" 2>/dev/null; do sleep 1; done
  [ -d "$2" ] && stop_cluster "$2"
  exit 0
fi

tmp=$(mktemp -d /tmp/aerobat-slurm.XXXXXX)
chmod 755 "$tmp"  # munged requires its socket's folders to be searchable by all
conf=$tmp/slurm.conf
host=$(hostname -s)
setsid "$0" --watch "$tmp" "$$" </dev/null >/dev/null 2>&1 &
watchdog=$!

cleanup() {
  local rc=$?
  trap - EXIT INT TERM HUP
  if [ "$rc" -ne 0 ]; then
    for f in slurmctld slurmd; do
      [ -f "$tmp/log/$f.log" ] && { echo "---- last lines of $f.log"; tail -n 15 "$tmp/log/$f.log"; }
    done
  fi
  stop_cluster "$tmp"
  kill "$watchdog" 2>/dev/null
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
trap 'exit 129' HUP

# A port nothing listens on (checked for the port and the next one).
free_port() {
  local p
  for _ in $(seq 50); do
    p=$((20000 + RANDOM % 30000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null && ! (exec 3<>"/dev/tcp/127.0.0.1/$((p + 1))") 2>/dev/null; then
      echo "$p"
      return 0
    fi
  done
  return 1
}

mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log"
chmod 755 "$tmp/munge"
mungekey --create --keyfile="$tmp/munge/munge.key" >/dev/null || { echo "FAIL: mungekey"; exit 1; }
munged --socket="$tmp/munge/munge.sock" --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/munged.pid" \
  --log-file="$tmp/munge/munged.log" --seed-file="$tmp/munge/munged.seed" || {
  echo "FAIL: munged did not start:"; tail -n 5 "$tmp/munge/munged.log"; exit 1; }
pid_of "$tmp/munge/munged.pid" >/dev/null || { echo "FAIL: munged left no pid"; exit 1; }

port=$(free_port) || { echo "FAIL: no free port"; exit 1; }
cat > "$conf" <<EOF
# Generated by tests/cluster/slurm_cluster.sh: a one-node test cluster, removed on exit.
ClusterName=aerobattest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
MaxArraySize=${SLURM_CLUSTER_MAX_ARRAY_SIZE:-4}
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
${SLURM_CLUSTER_EXTRA_CONF:-}
EOF
export SLURM_CONF=$conf

slurmctld || { echo "FAIL: slurmctld did not start"; exit 1; }
slurmd || { echo "FAIL: slurmd did not start"; exit 1; }
ready=0
for _ in $(seq 150); do
  if [ "$(sinfo -h -o %T 2>/dev/null)" = "idle" ]; then ready=1; break; fi
  sleep 0.2
done
[ "$ready" -eq 1 ] || { echo "FAIL: the node did not come up: $(sinfo 2>&1 | tail -n 1)"; exit 1; }
echo "slurm_cluster: node $host up (slurmctld port $port, SLURM_CONF=$conf)"

# Within a time limit, so that this script, not a test runner's SIGKILL, ends the command and
# then cleans up; a signal to this script is passed on to it.
timeout --kill-after=10 "${SLURM_CLUSTER_LIMIT_S:-900}" "$@" &
cmd=$!
trap 'kill -TERM "$cmd" 2>/dev/null' INT TERM HUP
wait "$cmd"
rc=$?
while kill -0 "$cmd" 2>/dev/null; do
  wait "$cmd"
  rc=$?
done
exit "$rc"
