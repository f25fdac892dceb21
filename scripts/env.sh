# Sourced by the scripts: what OpenMPI needs when run as root in containers and CI.
export OMPI_ALLOW_RUN_AS_ROOT=1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# nproc honours OMP_NUM_THREADS, which is set to 1 below (one thread per MPI rank): count the
# cores before that.
CORES="$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
HIBMPM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
JOBS="${JOBS:-$CORES}"
