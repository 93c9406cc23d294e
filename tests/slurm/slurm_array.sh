#!/usr/bin/env bash
# A real Slurm job array on this one machine: munged, slurmctld and slurmd started from a configuration generated
# in a temporary folder (private munge key and socket, ports of their own), a 4-task array of
# tools/render-array.sbatch over a 12-frame turntable (the scene's own range), a bounded wait, then each of the
# 12 outputs compared byte for byte with the same frame rendered alone, and each task's log checked for its own
# contiguous chunk (frames 1-3, 4-6, 7-9, 10-12). The daemons are shut down on every exit. Where one cannot start, the test fails
# with that daemon's own log.
#
#   bash tests/slurm/slurm_array.sh BUILD_DIR
set -uo pipefail
build=$(cd "${1:?usage: slurm_array.sh BUILD_DIR}" && pwd)
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
render=$build/apps/filiform-render
for tool in munged slurmctld slurmd sbatch scontrol sinfo; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found (bash third_party/setup.sh installs slurm-wlm and munge)"; exit 1; }
done
[ "$(id -u)" -eq 0 ] || { echo "FAIL: the daemons of this test run as root (SlurmUser=root); run it as root"; exit 1; }

dir=$(mktemp -d /tmp/filiform-slurm.XXXXXX)
export SLURM_CONF=$dir/slurm.conf
host=$(hostname -s)
cleanup() {
  # Nothing of the test is left running: the daemons are stopped and waited for (10 s at most, then killed).
  scontrol shutdown >/dev/null 2>&1
  pids=()
  for pid_file in "$dir/slurmctld.pid" "$dir/slurmd.pid" "$dir/munge/munged.pid"; do
    [ -f "$pid_file" ] && pids+=("$(cat "$pid_file")")
  done
  [ ${#pids[@]} -gt 0 ] && kill "${pids[@]}" 2>/dev/null
  for _ in $(seq 1 100); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  [ ${#pids[@]} -gt 0 ] && kill -9 "${pids[@]}" 2>/dev/null
  [ "${keep:-0}" = 1 ] || rm -rf "$dir"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for log in "$dir"/munge/munged.log "$dir"/slurmctld.log "$dir"/slurmd.log "$dir"/task-*.log; do
    [ -f "$log" ] && { echo "--- $log"; tail -n 20 "$log"; }
  done
  keep=1
  echo "(files kept in $dir)"
  exit 1
}

# Free ports for slurmctld and slurmd: a range that depends on the process id, checked against listening sockets.
port_free() { ! (ss -ltn 2>/dev/null || netstat -ltn 2>/dev/null) | grep -q ":$1 "; }
ctld_port=$((20000 + ($$ % 5000) * 2))
while ! port_free $ctld_port || ! port_free $((ctld_port + 1)); do ctld_port=$((ctld_port + 2)); done

mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/out"
head -c 1024 /dev/urandom > "$dir/munge/munge.key"
chmod 700 "$dir/munge" && chmod 600 "$dir/munge/munge.key"
munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" \
  || fail "munged did not start"
cat > "$SLURM_CONF" <<CONF
ClusterName=filiform-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$((ctld_port + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=filiform Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -i || fail "slurmctld did not start"
slurmd || fail "slurmd did not start"
for _ in $(seq 1 60); do
  sinfo -h -o %T 2>/dev/null | grep -qx idle && break
  sleep 0.5
done
sinfo -h -o %T 2>/dev/null | grep -qx idle || fail "the node did not come up idle: $(sinfo 2>&1)"

# 12 frames: a turntable with a keyed light, small enough for seconds per frame under the validation layer.
cat > "$dir/shot.json" <<'JSON'
{ "camera": {"eye": [0, 1.5, 1.6], "target": [0, 1.4, 0], "fov_y": 35, "width": 80, "height": 60,
             "turntable": {"frames": 12, "axis": [0, 1, 0]}},
  "background": [0.55, 0.62, 0.7, 1],
  "lights": [{"type": "spot", "position": [0.8, 2.6, 1.0], "direction": [-0.8, -1.2, -1.0], "cone_deg": 30,
              "keys": [{"frame": 1, "intensity": 1.0}, {"frame": 12, "intensity": 0.5}]}],
  "meshes": [{"shape": "sphere", "radius": 0.3, "subdivisions": 24, "translate": [0, 1.4, 0]},
             {"shape": "plane", "size": [3, 3], "translate": [0, 1.0, 0]}],
  "hair": [{"generator": "scalp", "seed": 3, "count": 300, "segments": 6, "length": 0.4,
            "sphere": {"center": [0, 1.4, 0], "radius": 0.3}}] }
JSON
cd "$dir"
job=$(sbatch --parsable --array=0-3 --cpus-per-task=1 --output="$dir/task-%a.log" \
  --export=ALL,FILIFORM_RENDER="$render",FILIFORM_EXT=png "$source_dir/tools/render-array.sbatch" shot.json out \
  2>&1) || fail "sbatch: $job"
# Bounded wait: the array leaves the queue, then every task must have completed with exit code 0.
for _ in $(seq 1 480); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$job" 2>/dev/null)" ] || fail "the job array did not finish within 240 s: $(squeue -j "$job")"
states=$(scontrol -o show job "$job" 2>&1 | grep -o "JobState=[A-Z_]* .*ExitCode=[0-9:]*" | sed 's/ .*ExitCode=/ ExitCode=/')
[ "$(echo "$states" | grep -c "JobState=COMPLETED ExitCode=0:0")" = 4 ] || fail "not every task completed: $states"

status=0
for task in 0 1 2 3; do
  log="$dir/task-$task.log"
  grep -q "slurm array task $task: 3 frame(s)" "$log" || { echo "FAIL: task $task: not 3 frames"; status=1; }
  for f in $((task * 3 + 1)) $((task * 3 + 2)) $((task * 3 + 3)); do
    grep -q "^frame $f \[" "$log" || { echo "FAIL: task $task did not render frame $f"; status=1; }
  done
done
for f in $(seq 1 12); do
  out=$(printf "$dir/out/frame.%04d.png" "$f")
  [ -f "$out" ] || { echo "FAIL: $out missing"; status=1; continue; }
  "$render" shot.json --frame-range "$f" -o "$dir/alone.png" -q || { echo "FAIL: frame $f alone"; status=1; continue; }
  cmp -s "$out" "$dir/alone.png" || { echo "FAIL: frame $f from the array differs from the frame rendered alone"; status=1; }
done
[ "$status" = 0 ] || fail "outputs"
echo "PASS: a 4-task Slurm array rendered frames 1-12 in contiguous chunks, each equal to the frame rendered alone"
