#!/usr/bin/env bash
# Renders the contact sheet of a random bank for docs/datasets.md ("Random parts"): `etalon synth --random-bank 8`
# writes the bank (with one tiny case, which is thrown away), then `etalon render` draws one scene with the 8 parts
# on a 4 × 2 grid of the belt, in index order (left to right, back row first), and the script prints their names.
# Usage: scripts/render_random_bank.sh [BUILD_DIR] [BANK_SEED] [OUT.png] [--thin-parts]
#        (defaults: build, 1, docs/images/random_parts_bank.png)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
etalon="${1:-$root/build}/bin/etalon"
seed="${2:-1}"
out="${3:-$root/docs/images/random_parts_bank.png}"
thin=("${@:4}")
[[ -x "$etalon" ]] || { echo "render_random_bank.sh: $etalon not found (build first)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$etalon" synth --random-bank 8 --bank-seed "$seed" "${thin[@]}" --count 1 --object-free 0 --width 64 --height 48 \
  --supersample 1 --out "$tmp/set" -q
python3 - "$tmp/set/index.json" "$tmp/sheet.json" <<'EOF'
import json, sys
models = json.load(open(sys.argv[1]))["models"]
objects = []
for i, m in enumerate(models):
    x, y = -0.225 + 0.15 * (i % 4), 0.085 - 0.17 * (i // 4)
    objects.append({"model": m, "position": [x, y, 0], "azimuth_deg": 20})
    print(f"{i}: {json.load(open(m))['name']}")
scene = {"_comment": "scripts/render_random_bank.sh: the parts of one random bank on a 4 x 2 grid",
         "camera": {"position": [0.0, -0.62, 0.55], "look_at": [0.0, -0.01, 0.0], "width": 1200, "height": 620,
                    "hfov_deg": 50},
         "sun": {"azimuth_deg": 210, "elevation_deg": 50}, "sky": {"diffuse_ratio": 0.3},
         "ground": {"height": 0, "albedo": 0.3}, "objects": objects,
         "render": {"shadows": True, "samples_per_pixel": 9}}
json.dump(scene, open(sys.argv[2], "w"), indent=1)
EOF
"$etalon" render "$tmp/sheet.json" -o "$out" --quiet
echo "$out"
