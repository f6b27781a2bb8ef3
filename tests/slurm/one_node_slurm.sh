# A private one-node Slurm (munged, slurmctld, slurmd) in a temporary folder; sourced by the
# Slurm tests. Nothing under /etc is touched: every Slurm command finds the generated slurm.conf
# through SLURM_CONF, and munge runs with its own key, socket and files in the folder.
#   slurm_start FOLDER   starts the three daemons, waits (bounded) until the node is idle
#   slurm_drain          cancels every batch job of this Slurm, waits (bounded) until none runs
#   slurm_stop           stops them (safe to call twice, and from a trap)

slurm_pids=()

slurm_free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}

slurm_start() {
  local root=$1
  mkdir -p "$root"/{munge,spool/ctld,spool/d,log}
  chmod 700 "$root/munge"
  dd if=/dev/urandom of="$root/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$root/munge/munge.key"
  export SLURM_TEST_MUNGE_SOCKET=$root/munge/munge.socket
  munged --force --socket="$SLURM_TEST_MUNGE_SOCKET" --key-file="$root/munge/munge.key" \
    --pid-file="$root/munge/munged.pid" --log-file="$root/log/munged.log" \
    --seed-file="$root/munge/munged.seed"
  local i
  for ((i = 0; i < 50; i++)); do [[ -S $SLURM_TEST_MUNGE_SOCKET ]] && break; sleep 0.1; done
  [[ -S $SLURM_TEST_MUNGE_SOCKET ]] || { echo "munged did not start" >&2; return 1; }
  slurm_pids+=("$(cat "$root/munge/munged.pid")")

  local host cpus memory
  host=$(hostname -s)
  cpus=$(nproc)
  memory=$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)
  cat > "$root/slurm.conf" <<CONF
ClusterName=liqdemtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(slurm_free_port)
SlurmdPort=$(slurm_free_port)
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SLURM_TEST_MUNGE_SOCKET
StateSaveLocation=$root/spool/ctld
SlurmdSpoolDir=$root/spool/d
SlurmctldPidFile=$root/slurmctld.pid
SlurmdPidFile=$root/slurmd.pid
SlurmctldLogFile=$root/log/slurmctld.log
SlurmdLogFile=$root/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=600
MessageTimeout=10
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$root/slurm.conf
  slurmctld -i -f "$SLURM_CONF"   # -i: ignore state left by an earlier controller
  for ((i = 0; i < 100; i++)); do [[ -s $root/slurmctld.pid ]] && break; sleep 0.1; done
  [[ -s $root/slurmctld.pid ]] || { echo "slurmctld did not start (log: $root/log/slurmctld.log)" >&2; return 1; }
  slurm_pids+=("$(cat "$root/slurmctld.pid")")
  slurmd -f "$SLURM_CONF"
  for ((i = 0; i < 100; i++)); do [[ -s $root/slurmd.pid ]] && break; sleep 0.1; done
  [[ -s $root/slurmd.pid ]] || { echo "slurmd did not start (log: $root/log/slurmd.log)" >&2; return 1; }
  slurm_pids+=("$(cat "$root/slurmd.pid")")
  local state=""
  for ((i = 0; i < 300; i++)); do
    state=$(sinfo -h -N -o %T 2>/dev/null | head -1)
    [[ $state == idle ]] && return 0
    sleep 0.1
  done
  echo "the node did not become idle (state '$state'; logs in $root/log)" >&2
  return 1
}

slurm_drain() {
  [[ -n ${SLURM_CONF:-} ]] || return 0
  scancel --user="$(id -un)" 2>/dev/null || true
  # Bounded: until no batch job of this Slurm runs (their slurmstepd ended) or 20 s passed.
  local i
  for ((i = 0; i < 40; i++)); do
    [[ -z $(squeue --noheader --states=running,completing 2>/dev/null) ]] && break
    sleep 0.5
  done
}

slurm_stop() {
  local pid i
  for pid in "${slurm_pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${slurm_pids[@]}"; do
    for ((i = 0; i < 50; i++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  slurm_pids=()
}
