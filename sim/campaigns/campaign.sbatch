#!/bin/bash
# One shard of a campaign per Slurm array task (docs/campaign.md, "On a cluster"):
#   sbatch --array=0-7 sim/campaigns/campaign.sbatch CAMPAIGN.toml OUT_DIR [SPINHOLD]
#   spinhold campaign merge OUT_DIR/shard-* --out OUT_DIR/all      # when the array is done
# SPINHOLD_CAMPAIGN_ARGS (exported to the tasks) adds options, e.g. "--runs 64".
# Each task runs the runs k = I (mod N) of the campaign on the cores Slurm gave it.
#SBATCH --job-name=spinhold-campaign
#SBATCH --cpus-per-task=2
#SBATCH --output=spinhold-campaign-%A_%a.log
set -euo pipefail
campaign=${1:?campaign file}
out=${2:?output folder}
spinhold=${3:-build/host-release/sim/spinhold}
: "${SLURM_ARRAY_TASK_ID:?run with sbatch --array}"
: "${SLURM_ARRAY_TASK_COUNT:?run with sbatch --array}"
# Array indices need not start at 0 (--array=1-8): the shard is the offset from the minimum.
shard=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
# shellcheck disable=SC2086  # the extra options are words
exec "$spinhold" campaign "$campaign" --jobs "${SLURM_CPUS_PER_TASK:-1}" --no-plots \
  ${SPINHOLD_CAMPAIGN_ARGS:-} \
  --shard "$shard/$SLURM_ARRAY_TASK_COUNT" --out "$out/shard-$shard"
