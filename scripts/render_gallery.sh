#!/usr/bin/env bash
# Renders the physics gallery of docs/physics.md: every scene of models/scenes/gallery/ (except the model
# landmark.json) to docs/images/physics_<name>.png with `etalon render`.
# Usage: scripts/render_gallery.sh [BUILD_DIR]   (default: build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
etalon="${1:-$root/build}/bin/etalon"
[[ -x "$etalon" ]] || { echo "render_gallery.sh: $etalon not found (build first)" >&2; exit 2; }
mkdir -p "$root/docs/images"
for scene in "$root"/models/scenes/gallery/*.json; do
  name="$(basename "$scene" .json)"
  [[ "$name" == landmark ]] && continue
  "$etalon" render "$scene" -o "$root/docs/images/physics_$name.png" --quiet
  echo "docs/images/physics_$name.png"
done
