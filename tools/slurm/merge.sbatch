#!/usr/bin/env bash
# The merge step after a sweep's job array (tools/slurm/submit runs it with
# --dependency=afterany:ARRAY_JOB): every shard log in OUTDIR -> OUTDIR/merged.jsonl.
#   sbatch merge.sbatch REARRANGE OUTDIR
#SBATCH --job-name=rearrange-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%j-merge.out
set -euo pipefail
bin="$1" out="$2"
shopt -s nullglob
logs=("$out"/shard-*.jsonl)
[ ${#logs[@]} -gt 0 ] || { echo "merge: no shard logs in $out" >&2; exit 2; }
"$bin" bench merge "${logs[@]}" -o "$out/merged.jsonl"
