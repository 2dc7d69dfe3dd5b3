#!/usr/bin/env bash
# The main job: set up, build, then run the quick bubbling demo (the unrolled slab of the paper's
# cell with the coarse LES air two-way coupled to the grains, Gamma = 6.5) into runs/demo
# (replacing an earlier demo run), writing front views, air and grain fields, series.csv and
# run.json. Another scene: scripts/run-demo.sh CASE.prm OUTPUT_DIR (e.g. cases/quick_dry_demo.prm).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
case_file="${1:-$root/cases/quick_bubbling_demo.prm}"
out="${2:-$root/runs/demo}"
"$root/build/coupled/airgrain-cell" "$case_file" --output "$out" --overwrite
echo "airgrain demo: results in $out"
echo "  front views:        $out/views/front_t*.png"
echo "  ParaView:           $out/particles.xdmf (grains), $out/air.xdmf (air pressure, velocity, air fraction; with air)"
echo "  time series:        $out/series.csv (bed_top, void_area, gap_pressure, ...)"
echo "  what ran, how long: $out/run.json"
