#!/usr/bin/env bash
# Renders the renderer-feature gallery of docs/features.md (bicubic patches, camera projections, textures,
# mirrors, glass and clouds) from models/scenes/features/*.json into docs/images/feature_*.png with the
# project's own `etalon render`.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${ETALON_BIN:-build/bin/etalon}
[ -x "$bin" ] || { echo "build etalon first (cmake --build build), or set ETALON_BIN" >&2; exit 1; }
mkdir -p docs/images
for scene in models/scenes/features/*.json; do
  name=$(basename "$scene" .json)
  "$bin" render "$scene" -o "docs/images/feature_${name}.png"
done
