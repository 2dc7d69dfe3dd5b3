#!/usr/bin/env bash
# The 3D chain's lifetime march on one and on two MPI ranks (docs/chain.md §8h), alternating:
# cases/chain_3d_lifetime.prm (11 beads, h = a/3) marched to AIRGRAIN_BENCH_END (default 1e-5 s:
# the setup with the static response and 2 steps), AIRGRAIN_BENCH_REPS rounds (default 3). Extra
# arguments are passed on (e.g. --set "Chain/number of beads=5"). Prints one CSV row per run:
# ranks, the march's wall seconds, of them its setup, the prestress's, CG iterations per step,
# steps and dofs (run.json). Quote medians and their ratio; the machine is shared.
#   bench/chain_march_mpi.sh [build-dir] [--set "..."]...
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build"
if [ $# -gt 0 ] && [ -d "$1" ]; then
  build="$1"
  shift
fi
exe="$build/vms_chain/airgrain-chain"
[ -x "$exe" ] || cmake --build "$build" --target airgrain-chain
command -v mpiexec > /dev/null || { echo "chain_march_mpi.sh: no mpiexec (apt-get install openmpi-bin)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
reps="${AIRGRAIN_BENCH_REPS:-3}"
end="${AIRGRAIN_BENCH_END:-1e-5}"
# as root, OpenMPI needs its run-as-root switches
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "# commit: $(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)," \
     "$(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
echo "ranks,march_s,setup_s,prestress_s,cg_iterations_per_step,steps,dofs"
figure() { grep -h "\"$1\"" "$2/run.json" | head -1 | sed 's/.*: //; s/,//'; }
for _ in $(seq "$reps"); do
  for np in 1 2; do
    out="$work/ranks_$np"
    rm -rf "$out"
    mpiexec --oversubscribe -np "$np" "$exe" "$root/cases/chain_3d_lifetime.prm" \
      --set "Prestress/3D/Lifetime/end time=$end" \
      --set "Prestress/3D/Lifetime/compare with rigid beads=false" "$@" --output "$out" --quiet
    echo "$np,$(figure 3d_lifetime_wall_seconds "$out"),$(figure 3d_lifetime_setup_seconds "$out")," \
         "$(figure 3d_prestress_wall_seconds "$out"),$(figure 3d_lifetime_cg_iterations_per_step "$out")," \
         "$(figure 3d_lifetime_steps "$out"),$(figure 3d_dofs "$out")" | tr -d ' '
  done
done
