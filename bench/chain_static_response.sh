#!/usr/bin/env bash
# The setup of the 3D chain's lifetime march with two airgrain-chain binaries, alternating
# (docs/chain.md §8i): cases/chain_3d_lifetime.prm (11 beads, h = a/3) marched to 1e-5 s (the
# setup with the static response, and 2 steps), AIRGRAIN_BENCH_REPS rounds (default 3), without
# the rigid-bead comparison. Prints one CSV row per run: which binary, the march's setup seconds
# and wall seconds, the static response's CG iterations (empty for a binary before 5550c11) and
# whether it stopped at negative curvature. Extra arguments are passed on (e.g.
# --set "Prestress/3D/Lifetime/unstable mode=true"). Quote medians and their ratio.
#   bench/chain_static_response.sh OLD_BINARY NEW_BINARY [--set "..."]...
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -ge 2 ] && [ -x "$1" ] && [ -x "$2" ] || {
  echo "usage: bench/chain_static_response.sh OLD_BINARY NEW_BINARY [--set ...]" >&2
  exit 2
}
old="$1" new="$2"
shift 2
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
reps="${AIRGRAIN_BENCH_REPS:-3}"
echo "# $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
echo "binary,setup_s,march_s,static_cg_iterations,static_negative_curvature"
figure() { grep -h "\"$1\"" "$2/run.json" | head -1 | sed 's/.*: //; s/,//'; }
for k in $(seq "$reps"); do
  for which in old new; do
    out="$work/$which$k"
    "${!which}" "$root/cases/chain_3d_lifetime.prm" --set "Prestress/3D/Lifetime/end time=1e-5" \
      --set "Prestress/3D/Lifetime/compare with rigid beads=false" "$@" --output "$out" \
      > "$out.log" 2>&1
    echo "$which,$(figure 3d_lifetime_setup_seconds "$out"),$(figure 3d_lifetime_wall_seconds "$out"),$(figure 3d_lifetime_static_cg_iterations "$out"),$(figure 3d_lifetime_static_negative_curvature "$out")"
  done
done
