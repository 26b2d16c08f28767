#!/usr/bin/env bash
# A sweep on a Slurm cluster: one array task per shard, then a merge job that runs once every
# task has succeeded. The merged directory is what `ftauv sweep` without shards writes (byte for
# byte; manifest.json aside, which records the command).
#
#   scripts/slurm-sweep.sh submit SPEC N OUT   submit N array tasks and the dependent merge job
#   scripts/slurm-sweep.sh local  SPEC N OUT   run the N tasks one after another here, then merge
#                                              (no Slurm needed: what tests/studies/sweep.rs runs)
#   scripts/slurm-sweep.sh task   SPEC N OUT   one array task (shard $SLURM_ARRAY_TASK_ID of N)
#   scripts/slurm-sweep.sh merge  SPEC N OUT   the merge job
#
# Task k writes OUT/shard-k (with --resume, so a requeued or restarted task completes its shard
# instead of starting over); the merge writes OUT/merged. SPEC and OUT must be on a file system
# every node sees, and the spec's paths (scenario file, model) are relative to the spec.
#
# Environment:
#   FTAUV            the ftauv binary (default: ftauv on PATH; e.g. target/release/ftauv)
#   SBATCH_OPTIONS   extra sbatch options for every job, e.g. "--partition=short --account=lab"
#   FTAUV_TIME       time limit of an array task (default 02:00:00)
#   FTAUV_CPUS       cores per array task (default 4; ftauv uses --threads of it)
#
# Example (2000 draws over 20 tasks of 4 cores):
#   FTAUV=$PWD/target/release/ftauv scripts/slurm-sweep.sh submit sweeps/paper-robustness.toml 20 /scratch/$USER/sweep
set -euo pipefail

usage() {
    sed -n '2,26p' "$0" >&2
    exit 2
}

[ $# -eq 4 ] || usage
mode=$1 spec=$2 n=$3 out=$4
ftauv=${FTAUV:-ftauv}
case $n in '' | *[!0-9]* | 0) echo "N must be a positive integer, not '$n'" >&2; exit 2 ;; esac

task() {
    local k=$1
    [ -n "$k" ] || { echo "task: SLURM_ARRAY_TASK_ID is not set (run under sbatch --array, or use 'local')" >&2; exit 2; }
    local threads=()
    [ -n "${SLURM_CPUS_PER_TASK:-}" ] && threads=(--threads "$SLURM_CPUS_PER_TASK")
    "$ftauv" sweep --spec "$spec" --shard "$k/$n" --out "$out/shard-$k" --resume "${threads[@]}"
}

merge() {
    local dirs=()
    for k in $(seq 1 "$n"); do dirs+=("$out/shard-$k"); done
    "$ftauv" merge --spec "$spec" --out "$out/merged" "${dirs[@]}"
}

case $mode in
submit)
    command -v sbatch >/dev/null || { echo "sbatch not found: is this a Slurm login node? ('local' runs the tasks here)" >&2; exit 2; }
    mkdir -p "$out/logs"
    # shellcheck disable=SC2086
    jobid=$(sbatch --parsable ${SBATCH_OPTIONS:-} --job-name=ftauv-sweep --array="1-$n" \
        --cpus-per-task="${FTAUV_CPUS:-4}" --time="${FTAUV_TIME:-02:00:00}" \
        --output="$out/logs/shard-%a.log" --export=ALL "$0" task "$spec" "$n" "$out")
    jobid=${jobid%%;*}
    # shellcheck disable=SC2086
    mergeid=$(sbatch --parsable ${SBATCH_OPTIONS:-} --job-name=ftauv-merge --dependency="afterok:$jobid" \
        --cpus-per-task=1 --time=00:30:00 --output="$out/logs/merge.log" --export=ALL "$0" merge "$spec" "$n" "$out")
    echo "submitted array job $jobid ($n tasks) and merge job ${mergeid%%;*}: results in $out/merged"
    ;;
task) task "${SLURM_ARRAY_TASK_ID:-}" ;;
merge) merge ;;
local)
    for k in $(seq 1 "$n"); do task "$k"; done
    merge
    ;;
*) usage ;;
esac
