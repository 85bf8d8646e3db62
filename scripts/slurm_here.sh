#!/usr/bin/env bash
# A private Slurm cluster on this machine: munge, slurmctld and slurmd, Debian's packages, every
# file under DIR, nothing of the system's own Slurm or munge touched. To try `sweep.py --backend
# slurm` and `run_swarm.sh --launcher srun` before a real cluster, and for the tests.
#
#   scripts/slurm_here.sh up DIR [--port P] [--cpus N] [--lab LAB --nodes K]
#                                     start it; prints the SLURM_CONF to export
#   scripts/slurm_here.sh down DIR    cancel every job, stop every daemon
#   scripts/slurm_here.sh status DIR  sinfo and squeue of it
#
# --port P: slurmctld listens on P and each slurmd on P + 1 (default 6817; below 7400, so no
# DDS domain's ports). Each node has --cpus N CPUs (default: nproc).
# One node (wf-node0) on 127.0.0.1 by default. --lab LAB --nodes K: K nodes, each a slurmd in a
# namespace of the network lab LAB (scripts/netlab.sh up LAB --agents K-1 first): wf-node0 in
# the fire server's namespace (198.18.LAB.1), wf-node<i> in agent i-1's (198.18.LAB.(127 + i)),
# the controller in the watcher's (198.18.LAB.3): srun then places each process in a network
# stack of its own. Run the Slurm commands in the watcher's namespace too
# (scripts/netlab.sh exec LAB watch -- salloc -N K ...). The daemons enter only a namespace's
# network (nsenter --net), not its /sys: slurmd needs the host's cgroups.
# Needs root (the daemons run as root, as SlurmUser and SlurmdUser). down removes no file: the
# logs stay in DIR/log.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
die() { echo "slurm_here: $*" >&2; exit 2; }
cmd="${1:-}"; dir="${2:-}"
case "$cmd" in
  -h|--help|"") sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  up|down|status) ;;
  *) die "unknown command '$cmd' (see --help)" ;;
esac
[ -n "$dir" ] || die "$cmd needs DIR"
shift 2
port=6817 cpus="$(nproc)" lab="" nodes=1
while [ $# -gt 0 ]; do
  case "$1" in
    --port) port="${2:-}"; shift 2 ;;
    --cpus) cpus="${2:-}"; shift 2 ;;
    --lab) lab="${2:-}"; shift 2 ;;
    --nodes) nodes="${2:-}"; shift 2 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$port" =~ ^[0-9]+$ ]] && [ "$port" -ge 1024 ] && [ "$port" -lt 7399 ] || die "--port $port: must be in [1024, 7398]"
[[ "$cpus" =~ ^[0-9]+$ ]] && [ "$cpus" -ge 1 ] || die "--cpus $cpus: must be a positive integer"
[[ "$nodes" =~ ^[0-9]+$ ]] && [ "$nodes" -ge 1 ] && [ "$nodes" -le 64 ] || die "--nodes $nodes: must be in [1, 64]"
[ -z "$lab" ] && [ "$nodes" -gt 1 ] && die "--nodes $nodes needs --lab LAB (a node per lab namespace)"
dir="$(mkdir -p "$dir" && cd "$dir" && pwd)" || die "cannot use $dir"
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"

# The controller's and each node's namespace (none: this one) and address. For down and status
# they are read back from the configuration.
ctl_ns="" ctl_addr=127.0.0.1
if [ -n "$lab" ]; then
  ctl_ns="wf$lab-w"
  ctl_addr="$(bash "$here/netlab.sh" addr "$lab" watch)" || exit 2
elif [ "$cmd" != up ] && [ -f "$conf" ]; then
  ctl_ns="$(sed -n 's/^# controller namespace: //p' "$conf")"
fi
node_ns() { [ -n "$lab" ] || return 0; if [ "$1" -eq 0 ]; then echo "wf$lab-fs"; else echo "wf$lab-a$(( $1 - 1 ))"; fi; }
node_addr() {
  [ -n "$lab" ] || { echo 127.0.0.1; return; }
  if [ "$1" -eq 0 ]; then bash "$here/netlab.sh" addr "$lab" fs; else bash "$here/netlab.sh" addr "$lab" agent $(( $1 - 1 )); fi
}
in_ns() { local ns="$1"; shift; if [ -n "$ns" ]; then nsenter --net="/run/netns/$ns" "$@"; else "$@"; fi; }

stop_pid() {  # pidfile: SIGTERM, up to 10 s, then SIGKILL
  local pid
  [ -f "$1" ] || return 0
  pid="$(cat "$1" 2>/dev/null)"
  [[ "$pid" =~ ^[0-9]+$ ]] || return 0
  kill -TERM "$pid" 2>/dev/null || return 0
  for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null
}

write_conf() {
  local i
  echo "# A private cluster made by scripts/slurm_here.sh (all of it under $dir)."
  echo "# controller namespace: $ctl_ns"
  cat <<CONF
ClusterName=wildfire
SlurmctldHost=$(hostname)($ctl_addr)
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
CONF
  for ((i = 0; i < nodes; i++)); do
    echo "NodeName=wf-node$i NodeHostname=$(hostname) NodeAddr=$(node_addr $i) CPUs=$cpus State=UNKNOWN"
  done
  echo "PartitionName=wildfire Nodes=wf-node[0-$((nodes - 1))] Default=YES MaxTime=INFINITE State=UP"
}

case "$cmd" in
  up)
    [ "$(id -u)" -eq 0 ] || die "must run as root (the daemons run as root)"
    for t in munged slurmctld slurmd sbatch nsenter; do
      command -v "$t" > /dev/null || die "'$t' is missing (scripts/setup.sh installs munge, slurmctld, slurmd, slurm-client)"
    done
    [ ! -f "$dir/ctld.pid" ] || ! kill -0 "$(cat "$dir/ctld.pid")" 2>/dev/null || die "a cluster runs in $dir (slurm_here.sh down $dir)"
    mkdir -p "$dir/munge" "$dir/state" "$dir/log" || die "cannot make $dir"
    for ((i = 0; i < nodes; i++)); do
      mkdir -p "$dir/spool/wf-node$i" || die "cannot make $dir/spool"
      ns="$(node_ns $i)"
      [ -z "$ns" ] || [ -e "/run/netns/$ns" ] || die "--lab $lab: no namespace $ns (scripts/netlab.sh up $lab --agents $((nodes - 1)))"
    done
    [ -f "$dir/munge/munge.key" ] || { head -c 1024 /dev/urandom > "$dir/munge/munge.key" && chmod 600 "$dir/munge/munge.key"; }
    munged --force --socket="$dir/munge/socket" --key-file="$dir/munge/munge.key" \
      --log-file="$dir/log/munged.log" --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/seed" ||
      die "munged did not start ($dir/log/munged.log)"
    write_conf > "$conf" || die "cannot write $conf"
    in_ns "$ctl_ns" slurmctld -f "$conf" || { "$0" down "$dir"; die "slurmctld did not start ($dir/log/slurmctld.log)"; }
    for ((i = 0; i < nodes; i++)); do
      in_ns "$(node_ns $i)" slurmd -f "$conf" -N "wf-node$i" ||
        { "$0" down "$dir"; die "slurmd did not start ($dir/log/slurmd.wf-node$i.log)"; }
    done
    for _ in $(seq 1 150); do
      [ "$(in_ns "$ctl_ns" sinfo -h -N -o '%t' 2>/dev/null | grep -cx idle)" -eq "$nodes" ] &&
        { echo "export SLURM_CONF=$conf"; exit 0; }
      sleep 0.1
    done
    tail -n 5 "$dir"/log/slurm*.log >&2
    "$0" down "$dir"
    die "the nodes did not come up idle in 15 s"
    ;;
  down)
    if [ -f "$conf" ] && { [ -z "$ctl_ns" ] || [ -e "/run/netns/$ctl_ns" ]; }; then
      in_ns "$ctl_ns" timeout 10 scancel --full --quiet --user=root > /dev/null 2>&1
    fi
    for f in "$dir"/slurmd.*.pid; do stop_pid "$f"; done
    stop_pid "$dir/ctld.pid"
    stop_pid "$dir/munge/munged.pid"
    left="$(pgrep -f -- "$conf|$dir/munge/socket" | tr '\n' ' ')"
    [ -z "$left" ] || { kill -KILL $left 2>/dev/null; die "down: killed what was left: $left"; }
    ;;
  status)
    in_ns "$ctl_ns" sinfo; in_ns "$ctl_ns" squeue
    ;;
esac
