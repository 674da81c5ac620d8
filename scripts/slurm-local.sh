#!/usr/bin/env bash
# A one-node Slurm on this machine, for trying scripts/sweep.sbatch as a job array the
# way a cluster runs it (make test-slurm). Debian's slurm-wlm daemons and munge, no
# systemd: munged, slurmctld and slurmd started directly with a minimal slurm.conf in
# a scratch folder.
#   scripts/slurm-local.sh start    install what is missing, start, wait until the node is idle
#   scripts/slurm-local.sh stop     stop what start started (by the pids it recorded)
#   scripts/slurm-local.sh status   0 if the node answers
#   scripts/slurm-local.sh env      print "export SLURM_CONF=..." for the client commands
# Environment: BIPED_SLURM_DIR (default /tmp/biped-slurm), BIPED_SLURM_PORTS ("6917 6918":
# slurmctld and slurmd ports; the defaults avoid Slurm's 6817/6818 of a real install).
# Needs root (slurmd runs jobs as any user; SlurmUser=root here).
set -euo pipefail
DIR=${BIPED_SLURM_DIR:-/tmp/biped-slurm}
CONF=$DIR/slurm.conf
read -r CTLD_PORT SLURMD_PORT <<<"${BIPED_SLURM_PORTS:-6917 6918}"
NODE=$(hostname -s)
export SLURM_CONF=$CONF

log() { echo "slurm-local: $*" >&2; }

alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

install_packages() {
  local pkgs=(slurmctld slurmd slurm-client munge) missing=()
  for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return
  log "installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  # policy-rc.d 101: the packages' init scripts must not start daemons of their own.
  local policy=/usr/sbin/policy-rc.d created=0
  if [ ! -e $policy ]; then
    printf '#!/bin/sh\nexit 101\n' | $sudo tee $policy >/dev/null && $sudo chmod +x $policy && created=1
  fi
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  [ $created -eq 1 ] && $sudo rm -f $policy
  return 0
}

munge_works() { munge -n 2>/dev/null | unmunge >/dev/null 2>&1; }

start_munge() {
  if munge_works; then return; fi  # a munged is already serving the default socket
  if [ ! -s /etc/munge/munge.key ]; then
    log "creating /etc/munge/munge.key"
    if command -v mungekey >/dev/null; then mungekey --create --force >/dev/null 2>&1 || true; fi
    [ -s /etc/munge/munge.key ] || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null
    chown munge:munge /etc/munge/munge.key 2>/dev/null || true
    chmod 0400 /etc/munge/munge.key
  fi
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null || true
  # --force: runs as root and accepts the ownership of the folders above (it warns).
  munged --force --pid-file="$DIR/run/munged.pid" >"$DIR/log/munged.out" 2>&1
  for _ in $(seq 50); do munge_works && return; sleep 0.1; done
  log "munged did not come up (see $DIR/log/munged.out)"
  exit 1
}

write_conf() {
  local cpus mem
  cpus=$(nproc)
  mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
  cat >"$CONF" <<EOF
# One-node Slurm for biped (scripts/slurm-local.sh); everything in $DIR.
ClusterName=biped
SlurmctldHost=$NODE
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MaxArraySize=100001
NodeName=$NODE CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
}

status() { alive "$DIR/run/slurmctld.pid" && sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; }

start() {
  if status; then log "already running ($CONF)"; return; fi
  install_packages
  mkdir -p "$DIR"/{state,spool,log,run}
  start_munge
  write_conf
  alive "$DIR/run/slurmctld.pid" || slurmctld -f "$CONF"
  alive "$DIR/run/slurmd.pid" || slurmd -f "$CONF"
  for _ in $(seq 120); do
    if status; then log "node $NODE idle ($CONF)"; return; fi
    # A node that was down when slurmctld last saw it comes back on request.
    scontrol update nodename="$NODE" state=resume >/dev/null 2>&1 || true
    sleep 0.5
  done
  log "the node did not become idle; logs in $DIR/log"
  sinfo >&2 || true
  exit 1
}

stop() {
  local f
  for f in slurmd slurmctld munged; do
    if alive "$DIR/run/$f.pid"; then
      kill "$(cat "$DIR/run/$f.pid")"
      for _ in $(seq 50); do alive "$DIR/run/$f.pid" || break; sleep 0.1; done
    fi
    rm -f "$DIR/run/$f.pid"
  done
  log "stopped"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) echo "export SLURM_CONF=$CONF" ;;
  *) echo "usage: $0 start|stop|status|env" >&2; exit 2 ;;
esac
