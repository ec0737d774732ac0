#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build, and run the main job on embedded defaults: the
# conveyor-robot cell (etalon demo conveyor) — a seeded stream of parts on a belt is photographed (simulated),
# recognised, and turned into grasp commands; it prints one line per part, the summary (accuracy, parts per
# second, latency) and where the pictures are (overlays and a contact sheet in out/conveyor).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build >> build.log 2>&1 || { tail -50 build.log; exit 1; }
./build/bin/etalon demo conveyor --out out/conveyor "$@"
