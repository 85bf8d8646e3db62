#!/bin/bash
# A team over the nodes of one Slurm allocation (README, "On a Slurm cluster"):
#   sbatch scripts/slurm/team.sbatch [RUN_SWARM_FLAGS...]     (from the checkout, on a shared file system)
# The fire server and the ground station run on the first node, the agents over the others;
# the run directory is runs/team-<job id> in the checkout unless the flags give --out.
#SBATCH --job-name=wildfire-team
#SBATCH --nodes=3
#SBATCH --time=00:30:00
#SBATCH --output=wildfire-team-%j.out
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:?run this through sbatch}"
exec bash scripts/run_swarm.sh --launcher srun --out "runs/team-$SLURM_JOB_ID" --no-plots "$@"
