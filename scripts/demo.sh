#!/usr/bin/env bash
# Installs what is needed, builds RockLab (Release) and runs the default demo: a granular column
# collapse. Outputs (summary.json, history.csv, ParaView snapshots and, when the render layer is
# built, PNG frames and an MP4) land in ./rocklab-out/demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
OUT="$(pwd)/rocklab-out/demo"
rm -rf "$OUT"
./build/app/rocklab run samples/demo/column_collapse.toml --out "$OUT"
if ./build/app/rocklab --help | grep -q '^  render'; then
  ./build/app/rocklab render "$OUT" --field displacement --video
  ./build/app/rocklab render "$OUT" --field forces
fi
echo "demo outputs: $OUT"
ls "$OUT"
