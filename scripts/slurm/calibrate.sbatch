#!/bin/bash
# An example Slurm batch script: a calibration of measured peaks on 64 ranks (docs/cluster.md).
# Rank 0 plans the tests and writes the run folder; ranks 1-63 run the shear tests. The folder must be
# on a file system every node sees only for the resume: rank 0 alone writes it.
# Submit:  sbatch scripts/slurm/calibrate.sbatch            Resume after a kill: sbatch --export=RESUME=1 ...
#SBATCH --job-name=shearbox-calibrate
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@120        # SIGTERM two minutes before the limit: running tests send their checkpoints
#SBATCH --output=calibrate-%j.log
set -euo pipefail
SHEARBOX=${SHEARBOX:-$HOME/shearbox/build/shearbox}
RUN=${RUN:-$HOME/runs/calibration}       # on a shared file system
export OMP_NUM_THREADS=1                 # one thread a rank: the ranks are the parallelism
if [ "${RESUME:-0}" = 1 ]; then
  # The same command again on its folder: the probe journal gives back every test that had come back.
  srun "$SHEARBOX" calibrate --resume "$RUN"
else
  srun "$SHEARBOX" calibrate --measured measured.csv --config my_soil.toml --packings 8 --out "$RUN"
fi
# With Open MPI's launcher instead of srun:  mpirun -n "$SLURM_NTASKS" "$SHEARBOX" calibrate ...
