#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for trying huecap_batch.sbatch and for the tests:
#
#   scripts/slurm/local_cluster.sh start DIR   # munged, slurmctld and slurmd under DIR, as root
#   export SLURM_CONF=DIR/slurm.conf; sbatch --array=0-2 ...
#   scripts/slurm/local_cluster.sh stop DIR    # stops the three daemons by their pid files
#
# Needs Debian's slurm-wlm and munge (scripts/setup.sh installs them) and root: slurmd starts
# jobs as their user. No systemd: each daemon runs in the foreground in the background of this
# shell, with its key, sockets, state and logs under DIR. Ports: $HUECAP_SLURM_PORT (slurmctld)
# and the one after it (slurmd), default 16817.
set -euo pipefail
cmd="${1:?usage: local_cluster.sh start|stop DIR}"
dir="$(mkdir -p "${2:?usage: local_cluster.sh start|stop DIR}" && cd "$2" && pwd)"

stop() {
  for d in slurmd slurmctld munged; do
    if [[ -f "$dir/$d.pid" ]]; then
      pid="$(cat "$dir/$d.pid")"
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      rm -f "$dir/$d.pid"
    fi
  done
}

if [[ "$cmd" == stop ]]; then stop; exit 0; fi
[[ "$cmd" == start ]] || { echo "usage: local_cluster.sh start|stop DIR" >&2; exit 2; }
[[ "$(id -u)" == 0 ]] || { echo "local_cluster.sh: needs root (slurmd runs jobs as their user)" >&2; exit 1; }
for tool in munged slurmctld slurmd sinfo; do
  command -v "$tool" >/dev/null || { echo "local_cluster.sh: $tool not installed (apt-get install slurm-wlm munge)" >&2; exit 1; }
done

port="${HUECAP_SLURM_PORT:-16817}"
host="$(hostname -s)"
mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
chmod 700 "$dir/munge"
if [[ ! -f "$dir/munge/munge.key" ]]; then
  head -c 1024 /dev/urandom > "$dir/munge/munge.key"
  chmod 400 "$dir/munge/munge.key"
fi
cat > "$dir/slurm.conf" <<CONF
ClusterName=huecap-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.daemon.pid
SlurmdPidFile=$dir/slurmd.daemon.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=2000 State=UNKNOWN
PartitionName=batch Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

stop  # daemons left by an earlier start in this folder
munged -F -f --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munge.seed" > "$dir/log/munged.out" 2>&1 &
echo $! > "$dir/munged.pid"
for _ in $(seq 50); do [[ -S "$dir/munge/munge.socket" ]] && break; sleep 0.1; done
export SLURM_CONF="$dir/slurm.conf"
slurmctld -D -i > "$dir/log/slurmctld.out" 2>&1 &
echo $! > "$dir/slurmctld.pid"
slurmd -D > "$dir/log/slurmd.out" 2>&1 &
echo $! > "$dir/slurmd.pid"
for _ in $(seq 150); do
  if sinfo -h -o %t 2>/dev/null | grep -qE '^idle'; then echo "export SLURM_CONF=$dir/slurm.conf"; exit 0; fi
  sleep 0.2
done
echo "local_cluster.sh: the node did not come up within 30 s; logs in $dir/log:" >&2
tail -n 5 "$dir/log/"*.log "$dir/log/"*.out >&2 2>/dev/null || true
stop
exit 1
