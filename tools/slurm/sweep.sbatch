#!/usr/bin/env bash
# One shard of an experiment sweep, as one task of a Slurm job array (tools/slurm/submit).
#   sbatch --array=1-N sweep.sbatch REARRANGE SPEC SIZE OUTDIR [REFERENCE_LOG]
# Task I of N runs `rearrange bench SPEC --shard I/N [--reference REFERENCE_LOG]` into
# OUTDIR/shard-I-of-N.jsonl; a requeued or rerun task resumes its own log.
#SBATCH --job-name=rearrange-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
bin="$1" spec="$2" size="$3" out="$4" reference="${5:-}"
i="${SLURM_ARRAY_TASK_ID:?run through sbatch --array}"
n="${SLURM_ARRAY_TASK_COUNT:?run through sbatch --array}"
size_args=()
[ -n "$size" ] && size_args=(--size "$size")
[ -n "$reference" ] && size_args+=(--reference "$reference")
mkdir -p "$out"
# exit 1 (a failed run is recorded in the log) is not a failed shard; exit 2 (bad input) is
rc=0
"$bin" bench "$spec" "${size_args[@]}" --shard "$i/$n" -o "$out/shard-$i-of-$n.jsonl" || rc=$?
[ "$rc" -le 1 ] || exit "$rc"
