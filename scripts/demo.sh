#!/usr/bin/env bash
# Installs what is needed, builds RockLab (Release) and runs the default demo. Everything lands in
# ./rocklab-out/demo:
#   column/    a granular column collapse (3,000 spheres): summary.json, history.csv, ParaView
#              snapshots, and (render layer) displacement frames + MP4, force chains, plots
#   triaxial/  a reduced Table 1 sandstone triaxial test (new bond model): stress-strain, cracks,
#              and its crack map
#   stone/     the scanned stone reconstructed with spherical harmonics (degree 15), its clump
#              and packed fill, report.json
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
B=./build/app/rocklab
OUT="$(pwd)/rocklab-out/demo"
rm -rf "$OUT"
mkdir -p "$OUT"
has() { $B --help | grep -q "^  $1 "; }

$B run samples/demo/column_collapse.toml --out "$OUT/column"
if has triaxial; then $B triaxial samples/demo/triaxial_demo.toml --out "$OUT/triaxial"; fi
if has reconstruct; then $B reconstruct samples/stones/low_res_AAA.ply --degree 15 --out "$OUT/stone"; fi
if has render; then
  $B render "$OUT/column" --field displacement --video
  $B render "$OUT/column" --field forces --no-plots --no-export
  if [ -d "$OUT/triaxial/snapshots" ]; then
    $B render "$OUT/triaxial" --field cracks
    $B render "$OUT/triaxial" --field displacement --no-plots --no-export
  fi
fi
echo
echo "demo outputs in $OUT:"
find "$OUT" -maxdepth 3 \( -name '*.png' -o -name '*.mp4' -o -name 'summary.json' -o -name 'report.json' \) | sort | head -40
