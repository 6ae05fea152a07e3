#!/usr/bin/env bash
#SBATCH --job-name=evorof
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --output=evorof-%j.out
# An evolution or a sweep over the ranks of an MPI job under Slurm (docs/distributed.md):
#
#   sbatch [--ntasks N] tools/evorof.sbatch run EXPERIMENT.toml RUN_DIR [evorof run flags]
#   sbatch [--ntasks N] tools/evorof.sbatch resume RUN_DIR
#   sbatch [--ntasks N] tools/evorof.sbatch sweep SWEEP.toml SWEEP_DIR [--jobs J]
#
# Submit from the repository root; the run directory must be on a file system every node
# sees. A job that ends early (time limit, a node lost) is continued by the `resume` form
# (or the same `sweep` line): from the last checkpoint, on any number of tasks.
# Inside the allocation OpenMPI's mpirun starts one rank per task; outside Slurm the script
# runs on this machine with EVOROF_RANKS ranks (default 2). EVOROF (default build/bin/evorof)
# is the executable; EVOROF_MPIRUN (default tools/mpirun: mpirun, as root allowed to run, with
# --oversubscribe outside an allocation when the ranks are more than the cores) the launcher.
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
fail() { echo "evorof.sbatch: $*" >&2; exit 2; }
evorof=${EVOROF:-build/bin/evorof}
[ -x "$evorof" ] || fail "$evorof: no evorof executable (build it, or set EVOROF)"
launcher=${EVOROF_MPIRUN:-tools/mpirun}
command -v "$launcher" >/dev/null || fail "$launcher not found (Debian package openmpi-bin)"
[ $# -ge 1 ] || fail "give run EXPERIMENT.toml RUN_DIR, resume RUN_DIR or sweep SWEEP.toml DIR"
mode=$1
shift
case $mode in
  run)
    [ $# -ge 2 ] || fail "run: give EXPERIMENT.toml RUN_DIR"
    [ -f "$1" ] || fail "$1: no such experiment file"
    arguments=(run "$1" --out "$2" "${@:3}")
    ;;
  resume)
    [ $# -eq 1 ] || fail "resume: give RUN_DIR"
    [ -d "$1" ] || fail "$1: no such run directory"
    arguments=(run --resume "$1")
    ;;
  sweep)
    [ $# -ge 2 ] || fail "sweep: give SWEEP.toml SWEEP_DIR"
    [ -f "$1" ] || fail "$1: no such sweep file"
    arguments=(sweep "$1" --out "$2" "${@:3}")
    ;;
  *) fail "$mode: expected run, resume or sweep" ;;
esac
launch=("$launcher")
if [ -z "${SLURM_JOB_ID:-}" ]; then
  # not under Slurm: this machine, as many ranks as asked (tools/mpirun: even beyond its cores)
  launch+=(-np "${EVOROF_RANKS:-2}")
fi
exec "${launch[@]}" "$evorof" "${arguments[@]}"
