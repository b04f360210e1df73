#!/bin/bash
# A sweep as a Slurm job array: task K of N runs shard K/N into its own
# directory on the shared file system; a job that depends on the array
# merges them (docs/sweeps.md, "Shards").
#
#   sbatch --array=1-16 scripts/sweep-slurm.sh study.yaml out/study
#   sbatch --dependency=afterok:JOBID --wrap 'formation sweep merge out/study/shard-* --out out/study/all'
#
# A task that is preempted or times out is resubmitted as it is: it resumes
# from its directory's rows.
#SBATCH --job-name=formation-sweep
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --requeue
set -euo pipefail
spec=${1:?usage: sweep-slurm.sh SPEC.yaml OUT_DIR}
out=${2:?usage: sweep-slurm.sh SPEC.yaml OUT_DIR}
k=${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=1-N}
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array: sbatch --array=1-N}
formation=${FORMATION:-formation}
# SIGTERM from scancel or the time limit: the sweep writes what finished and exits 130.
exec "$formation" sweep "$spec" --shard "$k/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$out/shard-$k-of-$n" --quiet
