#!/usr/bin/env bash
#SBATCH --job-name=fuselab-shard
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=fuselab-shard-%A_%a.log
# Runs one FuseLab experiment as a Slurm array of N shards, then merges them in a dependent job.
#
# Submit from any folder (the script submits itself; paths are relative to that folder):
#   tools/sweep-slurm.sbatch EXPERIMENT.yaml|paper N OUT [fuselab run/paper options...]
# It submits `sbatch --array=0-(N-1)` of this file (each task runs
#   fuselab run EXPERIMENT.yaml --shard $((SLURM_ARRAY_TASK_ID+1))/N --out OUT.shards/shard-I --resume ...;
# --resume: a task that was preempted or requeued continues where it stopped, a finished one is a no-op)
# and then `sbatch --dependency=afterok:ARRAY_ID --kill-on-invalid-dep=yes` of a job running
#   fuselab merge OUT.shards/shard-1 ... OUT.shards/shard-N --out OUT
# (a task that fails for good makes the dependency invalid: the merge is then cancelled instead of
# pending forever; a requeued task keeps it waiting, and the merge runs once the task has succeeded).
# `paper` instead of an experiment shards `fuselab paper`. Every task uses --jobs $SLURM_CPUS_PER_TASK.
# Environment: FUSELAB (the binary, default build/release/fuselab of this checkout; build it once with tools/setup on
# a node that has the Debian packages), SBATCH_EXTRA (extra sbatch options, e.g. "--partition=short").
# Tested on a one-node Slurm 22.05 cluster, requeue included: tests/tools/slurm_test.sh (ctest -L slurm;
# docs/reliability.md, Sweeps). A requeued task waits AuthInfo's cred_expire + 1 s (121 s by default) before Slurm starts it again.
set -euo pipefail

if [ $# -lt 3 ]; then
  sed -n '6,21p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
experiment="$1"; shards="$2"; out="$3"; shift 3
case "$shards" in ''|*[!0-9]*) echo "sweep-slurm: N must be a positive whole number, got '$shards'" >&2; exit 2;; esac
if [ "$shards" -lt 1 ]; then echo "sweep-slurm: N must be at least 1" >&2; exit 2; fi
if [ "$experiment" = "paper" ]; then cmd=(paper); else cmd=(run "$experiment"); fi

if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  fuselab="${FUSELAB:?set by the submitting script}"
  # inside the array: one shard (Slurm starts batch scripts in the submission folder)
  i=$((SLURM_ARRAY_TASK_ID + 1))
  mkdir -p "$out.shards"
  exec "$fuselab" "${cmd[@]}" --shard "$i/$shards" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --out "$out.shards/shard-$i" --resume "$@"
fi

# on the login node: submit the array, then the merge that waits for every task to succeed
self="$(cd "$(dirname "$0")" && pwd)/$(basename "$0")"
fuselab="${FUSELAB:-$(dirname "$(dirname "$self")")/build/release/fuselab}"
export FUSELAB="$fuselab"  # sbatch passes the environment on to the tasks
if [ ! -x "$fuselab" ]; then echo "sweep-slurm: $fuselab not found (build it with tools/setup, or set FUSELAB)" >&2; exit 2; fi
# shellcheck disable=SC2086
array_id=$(sbatch --parsable ${SBATCH_EXTRA:-} --array=0-$((shards - 1)) "$self" "$experiment" "$shards" "$out" "$@")
array_id="${array_id%%;*}"  # --parsable prints "id" or "id;cluster"
dirs=""
for i in $(seq 1 "$shards"); do dirs="$dirs $(printf '%q' "$out.shards/shard-$i")"; done
# shellcheck disable=SC2086
merge_id=$(sbatch --parsable ${SBATCH_EXTRA:-} --job-name=fuselab-merge --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
  --output="fuselab-merge-%j.log" --wrap="$(printf '%q' "$fuselab") merge$dirs --out $(printf '%q' "$out") --force")
echo "sweep-slurm: array job $array_id ($shards shards of ${cmd[*]}), merge job ${merge_id%%;*} into $out"
