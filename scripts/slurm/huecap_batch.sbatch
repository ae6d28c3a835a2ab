#!/bin/bash
# One shard of a huecap batch manifest per Slurm array task.
#
#   sbatch --array=0-9 scripts/slurm/huecap_batch.sbatch takes.csv [huecap batch options]
#
# Task k of an array of N tasks runs rows r with r mod N == k (`huecap batch --shard auto` reads
# SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT). Rows run as separate
# huecap processes, --cpus-per-task at once. The manifest's folder must be on a file system every
# node sees; outputs are renamed into place when complete, so tasks never see half-written
# files. Submitting the same array again finishes only the rows still missing or failed; a task
# exits 1 when one of its rows failed (`huecap batch status takes.csv` lists them).
# $HUECAP names the huecap executable (default: huecap on PATH).
#SBATCH --job-name=huecap-batch
#SBATCH --cpus-per-task=1
#SBATCH --output=huecap-batch-%A_%a.out
set -euo pipefail
manifest="${1:?usage: sbatch --array=0-N huecap_batch.sbatch MANIFEST.csv [huecap batch options]}"
shift
exec "${HUECAP:-huecap}" batch "$manifest" --shard auto --jobs "${SLURM_CPUS_PER_TASK:-1}" "$@"
