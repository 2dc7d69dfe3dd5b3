#!/usr/bin/env bash
# The main job: set up, build, then run the quick dry vibrated-cell demo into runs/demo
# (replacing an earlier demo run), writing snapshots, pictures and run.json.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
case_file="${1:-$root/cases/quick_dry_demo.prm}"
out="${2:-$root/runs/demo}"
"$root/build/coupled/airgrain-cell" "$case_file" --output "$out" --overwrite
echo "airgrain demo: results in $out (front views: $out/views/*.png, ParaView: $out/particles.xdmf)"
