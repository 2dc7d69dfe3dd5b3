#!/usr/bin/env bash
# The mesh-free air's linear solvers against each other (docs/meshfree.md §5): the moving-grain
# chain scene (cases/meshfree_chain_scene_small.prm, 5 rows of grains, quasi-2D, 6 nodes per
# diameter, unsteady Stokes) made wider row by row, a few air steps each with UMFPACK ("direct")
# and with FGMRES + the block preconditioner ("trilinos block"). The cloud check stays on (without
# it the first cloud of the 960-grain bed has a growing mode: Courant 11 after 4 air steps); its
# time is reported apart (node generation, with the check's two factorizations or AMG set-ups and
# 60 solves). Prints one CSV row per run: grains, air nodes, solver, air steps, wall seconds of
# the air steps (set-up of the LU / AMG hierarchies included where a step needs them) and per air
# step, nodes x air steps per second, seconds of node generation and cloud check. Repeat with AIRGRAIN_BENCH_REPS (median of them in the
# table of docs/meshfree.md); AIRGRAIN_BENCH_ROWS sets the grains per row (space-separated) and
# AIRGRAIN_BENCH_DIRECT_MAX the widest row still run with the direct solver.
#   bench/run_meshfree_solver_benchmark.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
exe_built="$build/meshfree/airgrain-meshfree"
[ -x "$exe_built" ] || cmake --build "$build" --target airgrain-meshfree
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
install -m 755 "$exe_built" "$work/airgrain-meshfree" # a private copy, as run_dem_benchmark.sh
reps="${AIRGRAIN_BENCH_REPS:-1}"
rows="${AIRGRAIN_BENCH_ROWS:-12 48 192}"
direct_max="${AIRGRAIN_BENCH_DIRECT_MAX:-48}"
echo "# commit: $(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)," \
     "$(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
echo "grains,air_nodes,solver,air_steps,air_seconds,seconds_per_air_step,node_steps_per_second,check_seconds"
for per_row in $rows; do
  for solver in direct "trilinos block"; do
    if [ "$solver" = direct ] && [ "$per_row" -gt "$direct_max" ]; then continue; fi
    for rep in $(seq "$reps"); do
      out="$work/run_${per_row}_${rep}"
      rm -rf "$out"
      rc=0
      log=$("$work/airgrain-meshfree" "$root/cases/meshfree_chain_scene_small.prm" --output "$out" \
        --set "Assembly/grains=$((5 * per_row))" --set "Assembly/grains per row=$per_row" \
        --set "Air/linear solver=$solver" \
        --set "Run/end time=2.5e-5" 2>&1) || rc=$?
      if [ "$rc" -ne 0 ]; then # a failed run: its row says so, the others still run
        echo "$((5 * per_row)),,$solver,failed (exit $rc): $(grep -m1 -i 'error\|instabil' <<<"$log")"
        continue
      fi
      nodes=$(sed -n 's/.* \([0-9]*\) air nodes.*/\1/p' <<<"$log" | head -1)
      steps=$(sed -n 's/.*end time reached after \([0-9]*\) air steps.*/\1/p' <<<"$log")
      air=$(sed -n 's/^ *air (mesh-free VMS) *\([0-9.]*\) s.*/\1/p' <<<"$log")
      gen=$(sed -n 's/^ *node generation *\([0-9.]*\) s.*/\1/p' <<<"$log")
      awk -v g=$((5 * per_row)) -v n="$nodes" -v s="$solver" -v k="$steps" -v a="$air" -v c="$gen" \
        'BEGIN { printf "%d,%d,%s,%d,%.3f,%.4f,%.0f,%.2f\n", g, n, s, k, a, a / k, n * k / a, c }'
    done
  done
done
