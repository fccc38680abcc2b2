#!/usr/bin/env bash
# Merges the shards pamdp-array.sbatch computed into one results directory, equal to an
# unsharded `pamdp run` (docs/cluster.md):
#
#   sbatch --dependency=afterok:$jobid scripts/slurm/pamdp-merge.sbatch CONFIG [SHARDS] [OUT]
#SBATCH --job-name=pamdp-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
#SBATCH --output=logs/pamdp-merge-%j.out
set -euo pipefail
config=${1:?usage: sbatch pamdp-merge.sbatch CONFIG [SHARDS] [OUT]}
shards=${2:-shards}
name=$(basename "$config" .toml)
out=${3:-results/$name}
pamdp merge --out "$out" "$shards/$name"-*
