#!/usr/bin/env bash
# A private Slurm cluster on this machine: munge, slurmctld and one slurmd, Debian's packages,
# every file under DIR, nothing of the system's own Slurm or munge touched. To try
# `sweep.py --backend slurm` before a real cluster, and for the tests.
#
#   scripts/slurm_here.sh up DIR [--port P] [--cpus N]   start it; prints the SLURM_CONF to export
#   scripts/slurm_here.sh down DIR                        cancel every job, stop every daemon
#   scripts/slurm_here.sh status DIR                      sinfo and squeue of it
#
# --port P: slurmctld listens on 127.0.0.1:P and slurmd on P + 1 (default 6817; below 7400, so
# no DDS domain's ports). The node is called wf-node0 and has --cpus N CPUs (default: nproc).
# Needs root (the daemons run as root, as SlurmUser and SlurmdUser). down removes no file: the
# logs stay in DIR/log.
set -uo pipefail
die() { echo "slurm_here: $*" >&2; exit 2; }
cmd="${1:-}"; dir="${2:-}"
case "$cmd" in
  -h|--help|"") sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  up|down|status) ;;
  *) die "unknown command '$cmd' (see --help)" ;;
esac
[ -n "$dir" ] || die "$cmd needs DIR"
shift 2
port=6817 cpus="$(nproc)"
while [ $# -gt 0 ]; do
  case "$1" in
    --port) port="${2:-}"; shift 2 ;;
    --cpus) cpus="${2:-}"; shift 2 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$port" =~ ^[0-9]+$ ]] && [ "$port" -ge 1024 ] && [ "$port" -lt 7399 ] || die "--port $port: must be in [1024, 7398]"
[[ "$cpus" =~ ^[0-9]+$ ]] && [ "$cpus" -ge 1 ] || die "--cpus $cpus: must be a positive integer"
dir="$(mkdir -p "$dir" && cd "$dir" && pwd)" || die "cannot use $dir"
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"

stop_pid() {  # pidfile: SIGTERM, up to 10 s, then SIGKILL
  local pid
  [ -f "$1" ] || return 0
  pid="$(cat "$1" 2>/dev/null)"
  [[ "$pid" =~ ^[0-9]+$ ]] || return 0
  kill -TERM "$pid" 2>/dev/null || return 0
  for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null
}

case "$cmd" in
  up)
    [ "$(id -u)" -eq 0 ] || die "must run as root (the daemons run as root)"
    for t in munged slurmctld slurmd sbatch; do
      command -v "$t" > /dev/null || die "'$t' is missing (scripts/setup.sh installs munge, slurmctld, slurmd, slurm-client)"
    done
    [ ! -f "$dir/ctld.pid" ] || ! kill -0 "$(cat "$dir/ctld.pid")" 2>/dev/null || die "a cluster runs in $dir (slurm_here.sh down $dir)"
    mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log" || die "cannot make $dir"
    [ -f "$dir/munge/munge.key" ] || { head -c 1024 /dev/urandom > "$dir/munge/munge.key" && chmod 600 "$dir/munge/munge.key"; }
    munged --force --socket="$dir/munge/socket" --key-file="$dir/munge/munge.key" \
      --log-file="$dir/log/munged.log" --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/seed" ||
      die "munged did not start ($dir/log/munged.log)"
    cat > "$conf" <<EOF
# A private cluster made by scripts/slurm_here.sh (all of it under $dir).
ClusterName=wildfire
SlurmctldHost=$(hostname)(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/ctld.pid
SlurmdPidFile=$dir/slurmd.%n.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.%n.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
ReturnToService=2
MinJobAge=600
KillWait=20
NodeName=wf-node0 NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=wildfire Nodes=wf-node0 Default=YES MaxTime=INFINITE State=UP
EOF
    slurmctld -f "$conf" || { "$0" down "$dir"; die "slurmctld did not start ($dir/log/slurmctld.log)"; }
    slurmd -f "$conf" -N wf-node0 || { "$0" down "$dir"; die "slurmd did not start ($dir/log/slurmd.wf-node0.log)"; }
    for _ in $(seq 1 100); do
      sinfo -h -o '%t' 2>/dev/null | grep -qx idle && { echo "export SLURM_CONF=$conf"; exit 0; }
      sleep 0.1
    done
    tail -n 5 "$dir/log/slurmctld.log" "$dir/log/slurmd.wf-node0.log" >&2
    "$0" down "$dir"
    die "the node did not come up idle in 10 s"
    ;;
  down)
    [ -f "$conf" ] && timeout 10 scancel --full --quiet --user=root > /dev/null 2>&1
    stop_pid "$dir/slurmd.wf-node0.pid"
    stop_pid "$dir/ctld.pid"
    stop_pid "$dir/munge/munged.pid"
    left="$(pgrep -f -- "$conf|$dir/munge/socket" | tr '\n' ' ')"
    [ -z "$left" ] || { kill -KILL $left 2>/dev/null; die "down: killed what was left: $left"; }
    ;;
  status)
    sinfo; squeue
    ;;
esac
