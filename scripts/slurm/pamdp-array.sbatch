#!/usr/bin/env bash
# One shard of a pamdp experiment per task of a Slurm job array (docs/cluster.md):
#
#   mkdir -p logs
#   jobid=$(sbatch --parsable --array=0-9 scripts/slurm/pamdp-array.sbatch configs/paper/platform-qpamdp-inf.toml)
#   sbatch --dependency=afterok:$jobid scripts/slurm/pamdp-merge.sbatch configs/paper/platform-qpamdp-inf.toml
#
# Task I of N computes the runs i with i mod N = I into SHARDS/NAME-I (NAME: the config file's
# name without .toml); a task that is pre-empted and requeued resumes its shard.
#SBATCH --job-name=pamdp
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=logs/pamdp-%A_%a.out
set -euo pipefail
config=${1:?usage: sbatch --array=0-N pamdp-array.sbatch CONFIG [SHARDS]}
shards=${2:-shards}
: "${SLURM_ARRAY_TASK_ID:?not in a Slurm job array (sbatch --array=0-N)}" "${SLURM_ARRAY_TASK_COUNT:?}"
name=$(basename "$config" .toml)
pamdp run "$config" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" --out "$shards/$name-$SLURM_ARRAY_TASK_ID"
