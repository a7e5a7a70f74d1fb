#!/usr/bin/env bash
# A single-node Slurm cluster on localhost, for the campaign's Slurm tests and for trying
# `campaign run --backend slurm` by hand:
#   tests/slurm/local-cluster.sh start    install what is missing (as root), start, wait for idle
#   tests/slurm/local-cluster.sh stop     stop the daemons this script started
#   tests/slurm/local-cluster.sh status
# Everything lives in $REMORA_SLURM_STATE (default /tmp/remora-slurm): slurm.conf, state,
# spool, logs, the daemons' pids, and `env`, one SLURM_CONF=... line that clients (and the
# tests) need, since the cluster is not in /etc/slurm. Munge is skipped: auth/none and
# cred/none, fine for a cluster that only localhost can reach.
set -euo pipefail

state=${REMORA_SLURM_STATE:-/tmp/remora-slurm}
conf=$state/slurm.conf
packages=(slurmctld slurmd slurm-client)
started_at=$EPOCHREALTIME

say() { printf 'local-cluster: %s\n' "$*" >&2; }
fail() { say "cannot start: $*"; exit 1; }
elapsed() { awk -v from="$started_at" -v to="$EPOCHREALTIME" 'BEGIN { printf "%.1f s", to - from }'; }

# True when the pid in FILE is a live process.
alive() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
    local limit=$1
    shift
    for ((tick = 0; tick < limit * 5; ++tick)); do
        "$@" >/dev/null 2>&1 && return 0
        sleep 0.2
    done
    return 1
}

controller_up() { SLURM_CONF=$conf scontrol ping | grep -q UP; }
node_idle() { SLURM_CONF=$conf sinfo -h -o %t | grep -q -x idle; }

install_packages() {
    local missing=()
    for package in "${packages[@]}"; do
        dpkg-query -W -f='${Status}\n' "$package" 2>/dev/null | grep -q "install ok installed" ||
            missing+=("$package")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    say "installing ${missing[*]}"
    # No daemon may start from a package's postinst: this script starts its own.
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -q --no-install-recommends "${missing[@]}" >"$state/apt.log" 2>&1 ||
        { apt-get update -q >>"$state/apt.log" 2>&1 &&
            apt-get install -y -q --no-install-recommends "${missing[@]}" >>"$state/apt.log" 2>&1; } ||
        fail "apt-get install ${missing[*]} failed (see $state/apt.log)"
    say "installed in $(elapsed)"
}

write_conf() {
    local host node
    host=$(hostname -s)
    # This machine's CPUs, sockets and memory as slurmd sees them: the node's first line.
    node=$(slurmd -C | head -n 1)
    [[ $node == NodeName=* ]] || fail "slurmd -C printed no node line"
    mkdir -p "$state/ctld" "$state/spool" "$state/log"
    cat >"$conf" <<CONF
ClusterName=remora-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# Cores only: memory as a consumable resource (CR_Core_Memory) without DefMemPerCPU runs
# array tasks one at a time.
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# No accounting: sacct fails, squeue and scontrol answer.
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# Jobs start about a second after submission instead of at the next scheduling cycle.
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
ReturnToService=2
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.daemon.pid
SlurmdPidFile=$state/slurmd.daemon.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
    echo "SLURM_CONF=$conf" >"$state/env"
}

# Runs a daemon in the foreground of a background process, so that $! is its pid.
start_daemon() {
    local name=$1
    alive "$state/$name.pid" && return 0
    nohup "/usr/sbin/$name" -D -f "$conf" </dev/null >"$state/log/$name.out" 2>&1 &
    echo $! >"$state/$name.pid"
}

start() {
    if alive "$state/slurmctld.pid" && alive "$state/slurmd.pid" && controller_up; then
        say "already running (SLURM_CONF=$conf)"
        return 0
    fi
    [ "$(id -u)" -eq 0 ] || fail "needs root to install Slurm and run slurmd (uid $(id -u))"
    mkdir -p "$state"
    install_packages
    alive "$state/slurmctld.pid" || write_conf
    start_daemon slurmctld
    wait_for 30 controller_up ||
        fail "slurmctld not UP after 30 s (see $state/log/slurmctld.log)"
    say "slurmctld UP after $(elapsed)"
    start_daemon slurmd
    wait_for 60 node_idle || fail "node not idle after 60 s (see $state/log/slurmd.log)"
    say "node idle after $(elapsed): export SLURM_CONF=$conf"
}

stop() {
    # Only the daemons this script started, by the pids it recorded.
    for name in slurmd slurmctld; do
        if alive "$state/$name.pid"; then
            kill "$(cat "$state/$name.pid")"
            wait_for 10 bash -c "! kill -0 $(cat "$state/$name.pid")" ||
                kill -9 "$(cat "$state/$name.pid")" 2>/dev/null || true
            say "stopped $name"
        fi
        rm -f "$state/$name.pid"
    done
}

case ${1:-} in
start) start ;;
stop) stop ;;
status) alive "$state/slurmctld.pid" && alive "$state/slurmd.pid" && controller_up ;;
*)
    echo "usage: $0 start|stop|status" >&2
    exit 2
    ;;
esac
