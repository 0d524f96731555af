# A real one-node Slurm cluster on localhost for tests/cluster (sourced): munged, slurmctld and one
# slurmd started as root with a generated slurm.conf in a scratch directory, and stopped by the
# pids they recorded. slurm_start returns non-zero with the reason in $slurm_unavailable when the
# daemons cannot run here (not root, packages missing, a daemon that does not come up).
slurm_pids=()
slurm_unavailable=""

slurm_free_port() {
  local port
  for _ in $(seq 1 50); do
    port=$((20000 + RANDOM % 40000))
    if ! (echo > "/dev/tcp/127.0.0.1/$port") 2> /dev/null; then echo "$port"; return 0; fi
  done
  return 1
}

# slurm_start DIR: exports SLURM_CONF; the cluster has one node of this machine's CPUs. Every
# directory above DIR must be searchable by all (munged checks its socket's path).
slurm_start() {
  local dir=$1
  if [ "$(id -u)" != 0 ]; then slurm_unavailable="not root: munged, slurmctld and slurmd need it"; return 1; fi
  local tool
  for tool in munged mungekey slurmctld slurmd sbatch squeue scancel sinfo; do
    command -v "$tool" > /dev/null || { slurm_unavailable="'$tool' not installed (Debian packages slurm-wlm, munge)"; return 1; }
  done
  mkdir -p "$dir/munge-key" "$dir/munge" "$dir/state" "$dir/spool"
  chmod 755 "$dir" "$dir/munge"
  chmod 700 "$dir/munge-key"
  mungekey -c -k "$dir/munge-key/munge.key" > /dev/null 2>&1 || { slurm_unavailable="mungekey failed"; return 1; }
  chmod 400 "$dir/munge-key/munge.key"
  local socket=$dir/munge/munge.socket
  if ! munged --key-file="$dir/munge-key/munge.key" --socket="$socket" \
      --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge-key/munged.log" \
      --seed-file="$dir/munge-key/munged.seed" > "$dir/munged.out" 2>&1; then
    slurm_unavailable="munged did not start: $(cat "$dir/munged.out")"
    return 1
  fi
  slurm_pids+=("$(cat "$dir/munge/munged.pid")")
  local controller_port node_port cpus memory_mb host
  controller_port=$(slurm_free_port) && node_port=$(slurm_free_port) || { slurm_unavailable="no free port"; return 1; }
  cpus=$(nproc)
  memory_mb=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.8 }' /proc/meminfo)
  host=$(hostname -s)
  cat > "$dir/slurm.conf" << CONF
ClusterName=lwirtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
SlurmctldPort=$controller_port
SlurmdPort=$node_port
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
DefMemPerCPU=256
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerParameters=sched_interval=1
NodeName=lwirnode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=lwir Nodes=lwirnode Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  local daemon
  for daemon in slurmctld slurmd; do
    local extra=()
    [ "$daemon" = slurmd ] && extra=(-N lwirnode)
    if ! "$daemon" -f "$SLURM_CONF" "${extra[@]}" > "$dir/$daemon.out" 2>&1; then
      slurm_unavailable="$daemon did not start: $(cat "$dir/$daemon.out") $(tail -n 5 "$dir/$daemon.log" 2> /dev/null)"
      return 1
    fi
    for _ in $(seq 1 50); do [ -s "$dir/$daemon.pid" ] && break; sleep 0.1; done
    [ -s "$dir/$daemon.pid" ] || { slurm_unavailable="$daemon wrote no pid file: $(tail -n 5 "$dir/$daemon.log" 2> /dev/null)"; return 1; }
    slurm_pids+=("$(cat "$dir/$daemon.pid")")
    [ "$daemon" = slurmctld ] && sleep 1
  done
  for _ in $(seq 1 60); do
    if sinfo -h -o %T 2> /dev/null | grep -q -E '^idle'; then return 0; fi
    sleep 0.5
  done
  slurm_unavailable="the node did not come up idle: $(sinfo 2>&1 | tail -n 2); $(tail -n 5 "$dir/slurmd.log")"
  return 1
}

# Stops every daemon slurm_start started, by its recorded pid (TERM, then KILL after 10 s).
slurm_stop() {
  local pid
  # Jobs first, so that no slurmstepd outlives its slurmd.
  [ ${#slurm_pids[@]} -gt 0 ] && [ -n "${SLURM_CONF:-}" ] && scancel --user="$(id -un)" 2> /dev/null && sleep 1
  for pid in "${slurm_pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  for _ in $(seq 1 100); do
    local alive=0
    for pid in "${slurm_pids[@]}"; do kill -0 "$pid" 2> /dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for pid in "${slurm_pids[@]}"; do kill -9 "$pid" 2> /dev/null || true; done
  slurm_pids=()
}
