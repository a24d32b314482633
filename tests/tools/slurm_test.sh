#!/usr/bin/env bash
# tools/sweep-slurm.sbatch on a real one-node Slurm cluster (ctest label `slurm`; docs/reliability.md, Sweeps).
#
# Usage: tests/tools/slurm_test.sh start|sweep|stop DIR
#   start  installs Debian's slurm-wlm and munge when missing (no service of theirs started), then runs
#          munged, slurmctld and slurmd in the foreground inside a network, PID, UTS and mount namespace
#          of their own (`unshare --net --pid --uts --mount-proc --fork --kill-child`, loopback up,
#          hostname fuselab-node, a /proc of the namespace's own so that proctrack/linuxproc finds the
#          tasks it must signal), every file of theirs (slurm.conf, key, sockets, spool, state, pid and
#          log files) in DIR; the PIDs go to DIR/pids. Waits until the node is idle.
#   sweep  submits `tools/sweep-slurm.sbatch paper 3 OUT --reps 2 --no-snapshots` twice and compares the
#          merged table1.json and validation.csv with an unsharded `fuselab paper` of the same options;
#          in the second sweep shard 2 is stopped on its first attempt once a unit of it is finished,
#          requeued (`scontrol requeue`) and must --resume from that unit.
#   stop   kills what DIR/pids records (each PID only while it is still the process that was recorded:
#          same start time), first the daemons with SIGTERM, then the namespace (SIGKILL to unshare and
#          to the namespace's first process, which takes every process inside with it).
# tests/CMakeLists.txt runs them as three tests: start (FIXTURES_SETUP), sweep, stop (FIXTURES_CLEANUP,
# so it runs after a failure too). Nothing is stopped by name.
set -euo pipefail
mode="${1:?start|sweep|stop DIR}"
dir="${2:?start|sweep|stop DIR}"
: "${FUSELAB_SOURCE_DIR:?}" "${FUSELAB_BINARY:?}"
# The namespaces and the daemons need root: not root, the script runs itself again through sudo (not
# interactive), or reports itself skipped (exit 77) when it cannot.
if [ "$(id -u)" != 0 ]; then
  if ! sudo -n true 2>/dev/null; then
    echo "skipped: needs root or password-less sudo (unshare --net --pid, Slurm's daemons as root)"
    exit 77
  fi
  exec sudo -n env FUSELAB_SOURCE_DIR="$FUSELAB_SOURCE_DIR" FUSELAB_BINARY="$FUSELAB_BINARY" PATH="$PATH" bash "$0" "$@"
fi
# shellcheck source=tests/tools/sweep_common.sh
source "$FUSELAB_SOURCE_DIR/tests/tools/sweep_common.sh"
node=fuselab-node
case "$dir" in *[[:space:]]*) fail "DIR must not hold spaces (it is written unquoted into the generated scripts)" ;; esac
export SLURM_CONF="$dir/slurm.conf"

start_time() { awk '{print $22}' "/proc/$1/stat" 2>/dev/null || true; }  # clock ticks after boot; "" when gone

# record NAME PID: one line "NAME PID START_TIME" in DIR/pids (outer PID namespace's numbers)
record() { echo "$1 $2 $(start_time "$2")" >>"$dir/pids"; }

# inside CMD...: runs a command in the cluster's namespaces
inside() { nsenter --target "$(awk '$1 == "nsinit" {print $2}' "$dir/pids")" --net --pid --uts -- "$@"; }  # (not --mount: it would move to its /)

stop_cluster() {
  [ -f "$dir/pids" ] || return 0
  local name pid st left=()
  while read -r name pid st; do
    if [ -n "$st" ] && [ "$(start_time "$pid")" = "$st" ]; then
      case "$name" in
        unshare|nsinit) ;;
        *) kill -TERM "$pid" 2>/dev/null && left+=("$pid") ;;
      esac
    fi
  done <"$dir/pids"
  for _ in $(seq 50); do  # up to 5 s for the daemons to end by themselves
    local alive=0
    for pid in "${left[@]}"; do [ -d "/proc/$pid" ] && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  while read -r name pid st; do
    if [ -n "$st" ] && [ "$(start_time "$pid")" = "$st" ]; then
      kill -KILL "$pid" 2>/dev/null || true
      echo "stop: killed $name ($pid)"
    fi
  done <"$dir/pids"
  mv "$dir/pids" "$dir/pids.stopped"
}

start_cluster() {
  stop_cluster  # a cluster left by an earlier run of this folder
  rm -rf "$dir"
  mkdir -p "$dir"/{munge,spool,state,log}
  chmod 755 "$dir" "$dir/munge"  # munged wants its socket's folder open to all (the key itself is 0400)
  install_debian slurm-wlm munge
  head -c 1024 /dev/urandom >"$dir/munge/munge.key"
  chmod 400 "$dir/munge/munge.key"
  cat >"$dir/slurm.conf" <<EOF
# One node, one partition, everything in $dir (tests/tools/slurm_test.sh)
ClusterName=fuselabtest
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire is also how long a requeued job waits before it is eligible again (default 120 s)
AuthInfo=socket=$dir/munge/munge.socket,cred_expire=10
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
# the main scheduler's pass every 5 s, not 60: a requeued job starts once eligible
SchedulerParameters=sched_interval=5
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MailProg=/bin/true
ReturnToService=2
JobRequeue=1
MinJobAge=600
KillWait=5
# the node as configured here, whatever the machine has (tasks ask for 2 CPUs)
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 NodeHostname=$node CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  # the namespace's first process: loopback up, its own hostname, the three daemons in the foreground
  cat >"$dir/cluster.sh" <<EOF
set -u
cd $dir  # the daemons' working folder (a core file of theirs lands here)
ip link set lo up
# a second loopback address: glibc's getaddrinfo (AI_ADDRCONFIG, which Slurm asks for) returns no IPv4
# address at all while 127.0.0.1 is the only one configured, and slurmd could not bind its port
ip addr add 127.0.0.2/8 dev lo
hostname $node
export SLURM_CONF=$dir/slurm.conf
munged -F --key-file=$dir/munge/munge.key --socket=$dir/munge/munge.socket --pid-file=$dir/munge/munged.pid \\
  --log-file=$dir/log/munged.log --seed-file=$dir/munge/munged.seed --origin=127.0.0.1 &
for _ in \$(seq 100); do [ -S $dir/munge/munge.socket ] && break; sleep 0.1; done
slurmctld -D -f $dir/slurm.conf &
slurmd -D -f $dir/slurm.conf &
wait
EOF
  setsid unshare --net --pid --uts --mount-proc --fork --kill-child bash "$dir/cluster.sh" </dev/null >"$dir/log/cluster.log" 2>&1 &
  local ns=$!
  for _ in $(seq 100); do [ "$(cat "/proc/$ns/comm" 2>/dev/null)" = unshare ] && break; sleep 0.05; done
  [ "$(cat "/proc/$ns/comm" 2>/dev/null)" = unshare ] || fail "unshare did not start"
  record unshare "$ns"
  local init=""
  for _ in $(seq 100); do
    init=$(awk '{print $1}' "/proc/$ns/task/$ns/children" 2>/dev/null || true)
    [ -n "$init" ] && break
    sleep 0.05
  done
  [ -n "$init" ] || fail "no process in the namespace"
  record nsinit "$init"
  # the daemons: the namespace's first process's children, by PID as seen from here
  local kids=""
  for _ in $(seq 100); do
    kids=$(cat "/proc/$init/task/$init/children" 2>/dev/null || true)
    [ "$(echo "$kids" | wc -w)" -ge 3 ] && break
    sleep 0.1
  done
  local k
  for k in $kids; do record "$(cat "/proc/$k/comm")" "$k"; done
  say "cluster started: $(tr '\n' ';' <"$dir/pids")"
  local state=""
  for _ in $(seq 60); do
    state=$(inside sinfo -h -o %T 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 1
  done
  [ "$state" = idle ] || { tail -n 20 "$dir"/log/*.log >&2; fail "node not idle after 60 s (state '$state')"; }
  say "node $node idle"
}

# wait_job ID: until the job (every task of an array) has ended, at most 300 s; prints its states
wait_job() {
  local states=""
  for _ in $(seq 300); do
    states=$(inside squeue -h -j "$1" -o %T 2>/dev/null | sort -u | tr '\n' ' ')
    [ -z "$states" ] && break
    sleep 1
  done
  [ -z "$states" ] || fail "job $1 still $states after 300 s"
  inside scontrol show job "$1" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr '\n' ' '
}

# submit RUNDIR: tools/sweep-slurm.sbatch from RUNDIR; sets array_id and merge_id
submit() {
  local line
  line=$(cd "$1" && inside "$FUSELAB_SOURCE_DIR/tools/sweep-slurm.sbatch" paper 3 out "${SWEEP_OPTS[@]}")
  echo "$line"
  array_id=$(echo "$line" | sed -n 's/.*array job \([0-9]*\) .*/\1/p')
  merge_id=$(echo "$line" | sed -n 's/.*merge job \([0-9]*\) .*/\1/p')
  if [ -z "$array_id" ] || [ -z "$merge_id" ]; then fail "cannot read the job ids from: $line"; fi
  # --kill-on-invalid-dep=yes, as Slurm 22.05 spells it in scontrol's output
  inside scontrol show job "$merge_id" | grep -q 'KillOInInvalidDependent=Yes' ||
    fail "merge job $merge_id not submitted with --kill-on-invalid-dep=yes"
}

# check_completed RUNDIR: every job COMPLETED, merge log clean, the bytes of the reference
check_completed() {
  local states
  states=$(wait_job "$array_id")
  say "array $array_id: $states"
  [[ "$states" =~ ^\ *3\ JobState=COMPLETED\ $ ]] || fail "array $array_id: $states"
  states=$(wait_job "$merge_id")
  say "merge $merge_id: $states"
  [[ "$states" =~ ^\ *1\ JobState=COMPLETED\ $ ]] || fail "merge $merge_id: $states ($(cat "$1"/fuselab-merge-*.log))"
  same_bytes "$1/out" "$dir/ref"
}

sweep() {
  [ -f "$dir/pids" ] || fail "no cluster (run start first)"
  rm -rf "$dir/ref" "$dir/run1" "$dir/run2"
  reference_run "$dir/ref"

  # 1. three shards, then the merge
  mkdir -p "$dir/run1"
  local t0; t0=$(date +%s)
  submit "$dir/run1"
  check_completed "$dir/run1"
  say "sweep 1 (3 shards + merge) identical to the unsharded run: $(( $(date +%s) - t0 )) s"

  # 2. shard 2 held on its first attempt after its first finished unit, requeued, resumed.
  # One CPU a task (--jobs 1): each unit file is written as it finishes and a resume keeps it as it is,
  # so its inode shows that the second attempt did not run it again.
  mkdir -p "$dir/run2"
  local wrapper="$dir/fuselab-held"
  cat >"$wrapper" <<EOF
#!/usr/bin/env bash
# FUSELAB for the second sweep: runs $FUSELAB_BINARY; array task 1 (shard 2) on its first attempt is
# stopped (SIGSTOP to its process group) once a unit of it is finished and recorded, and waits for
# $dir/run2/release.
set -u
real=$FUSELAB_BINARY
run=$dir/run2
shard=\$run/out.shards/shard-2
own=\$run/out.shards/shard-\$(( \${SLURM_ARRAY_TASK_ID:-0} + 1 ))
# one line per start: array task, Slurm's restart count, finished units already in its shard folder
echo "task=\${SLURM_ARRAY_TASK_ID:-none} restart=\${SLURM_RESTART_COUNT:-unset} units=\$(ls \$own/units 2>/dev/null | wc -l) \$*" >>\$run/attempts.log
if [ "\${SLURM_ARRAY_TASK_ID:-}" != 1 ] || [ "\${SLURM_RESTART_COUNT:-0}" != 0 ]; then exec "\$real" "\$@"; fi
setsid "\$real" "\$@" &
pid=\$!
while :; do
  if ! kill -0 \$pid 2>/dev/null; then echo "shard 2 ended before it was held" >>\$run/attempts.log; wait \$pid; exit; fi
  f=\$(ls \$shard/units 2>/dev/null | head -n 1)
  [ -n "\$f" ] && grep -q "\"\${f%.json}\"" \$shard/.fuselab-run.json 2>/dev/null && break
  sleep 0.05
done
kill -STOP -- -\$pid
ls -i \$shard/units >\$run/held-units.txt
echo "held pid=\$pid" >>\$run/attempts.log
touch \$run/held
for _ in \$(seq 3000); do [ -e \$run/release ] && break; sleep 0.1; done
echo "released" >>\$run/attempts.log
kill -CONT -- -\$pid
wait \$pid
EOF
  chmod +x "$wrapper"
  t0=$(date +%s)
  FUSELAB="$wrapper" SBATCH_EXTRA="--cpus-per-task=1" submit "$dir/run2"
  for _ in $(seq 300); do [ -e "$dir/run2/held" ] && break; sleep 0.5; done
  [ -e "$dir/run2/held" ] || { touch "$dir/run2/release"; fail "shard 2 was not held within 150 s"; }
  local task="${array_id}_1"
  inside squeue -h -j "$task" -o %T | grep -q RUNNING || fail "task $task not running while held"
  [ ! -e "$dir/run2/out.shards/shard-2/manifest.json" ] || fail "shard 2 finished before it was held"
  local held_at; held_at=$(date +%s)
  inside scontrol requeue "$task"
  say "requeued $task with $(wc -l <"$dir/run2/held-units.txt") unit(s) of shard 2 done"
  sleep 1
  say "after the requeue: $(inside scontrol show job "$task" | grep -o 'JobState=[A-Z_]*\|Restarts=[0-9]*\|SubmitTime=[^ ]*\|EligibleTime=[^ ]*' | tr '\n' ' ')"
  local started=""
  for _ in $(seq 360); do
    started=$(grep -c "^task=1 restart=1 " "$dir/run2/attempts.log" || true)
    [ "$started" -ge 1 ] && break
    sleep 0.5
  done
  [ "$started" -ge 1 ] || fail "requeued task did not start again within 180 s: $(inside scontrol show job "$task")"
  say "requeued task started again after $(( $(date +%s) - held_at )) s"
  check_completed "$dir/run2"
  grep -q '^released' "$dir/run2/attempts.log" && fail "the held attempt was released instead of requeued"
  grep -q "^task=1 restart=1 units=[1-9]" "$dir/run2/attempts.log" ||
    fail "the requeued attempt found no finished unit: $(cat "$dir/run2/attempts.log")"
  # the units finished before the requeue are the same files (same inodes): resumed, not run again
  local inode name
  while read -r inode name; do
    [ "$(stat -c %i "$dir/run2/out.shards/shard-2/units/$name")" = "$inode" ] ||
      fail "unit $name of shard 2 was written again after the requeue"
  done <"$dir/run2/held-units.txt"
  local total; total=$(ls "$dir/run2/out.shards/shard-2/units" | wc -l)
  [ "$(wc -l <"$dir/run2/held-units.txt")" -lt "$total" ] || fail "shard 2 had every unit when held"
  say "sweep 2 (shard 2 requeued, resumed: $(wc -l <"$dir/run2/held-units.txt") of $total units kept) identical: $(( $(date +%s) - t0 )) s"
  cat "$dir/run2/attempts.log"

  # 3. every task fails: the merge's dependency can never be met, and --kill-on-invalid-dep=yes cancels it
  mkdir -p "$dir/run3"
  printf '#!/bin/sh\n[ -n "${SLURM_ARRAY_TASK_ID:-}" ] && exit 1\nexec %q "$@"\n' "$FUSELAB_BINARY" >"$dir/fuselab-fail"
  chmod +x "$dir/fuselab-fail"
  t0=$(date +%s)
  FUSELAB="$dir/fuselab-fail" submit "$dir/run3"
  local states; states=$(wait_job "$array_id")
  [[ "$states" =~ ^\ *3\ JobState=FAILED\ $ ]] || fail "array $array_id: $states, not 3 FAILED"
  states=$(wait_job "$merge_id")
  [[ "$states" =~ ^\ *1\ JobState=CANCELLED\ $ ]] || fail "merge $merge_id: $states, not CANCELLED"
  [ ! -e "$dir/run3/out" ] || fail "a merge ran into run3/out"
  say "sweep 3 (every task failing): merge $merge_id cancelled after $(( $(date +%s) - t0 )) s"
}

case "$mode" in
  start) start_cluster ;;
  sweep) sweep ;;
  stop) stop_cluster ;;
  *) fail "mode must be start, sweep or stop" ;;
esac
