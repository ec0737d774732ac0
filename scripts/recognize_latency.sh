#!/usr/bin/env bash
# Process latency of `etalon recognize` (docs/recognition.md, "Process latency"): one process per photo of a
# set written by `etalon synth` (wall and CPU by /usr/bin/time), 20 × `etalon --help` (the start-up), and
# the medians of the processes' own timing_ms. Usage: scripts/recognize_latency.sh ETALON_BINARY SET_DIR
# (e.g. build/bin/etalon /tmp/recog_bench made by `etalon synth --out /tmp/recog_bench --count 20
# --object-free 4 --seed 11 --models models/parts/{bracket,cone,cube,flange,prism}.json`). Run from the source tree.
set -euo pipefail
B=$1; S=$2
M=(models/parts/bracket.json models/parts/cone.json models/parts/cube.json models/parts/flange.json models/parts/prism.json)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
for p in "$S"/part_*.png; do
  id=$(basename "$p" .png)
  /usr/bin/time -f "recognize $id %e %U %S" -a -o "$work/times" "$B" recognize --photo "$p" \
    --conditions "$S/$id.conditions.json" --models "${M[@]}" -o "$work/$id.json" -q
done
for i in $(seq 20); do /usr/bin/time -f "help $i %e %U %S" -a -o "$work/times" "$B" --help > /dev/null; done
echo "shared libraries: $(ldd "$B" | wc -l)"
python3 - "$work" <<'PY'
import glob, json, statistics as st, sys
w = sys.argv[1]
rows = [l.split() for l in open(f"{w}/times")]
for k in ["recognize", "help"]:
    wall = [float(r[2]) * 1000 for r in rows if r[0] == k]
    cpu = [(float(r[3]) + float(r[4])) * 1000 for r in rows if r[0] == k]
    print(f"{k}: n={len(wall)} wall median {st.median(wall):.0f} ms (min {min(wall):.0f}, max {max(wall):.0f}), CPU median {st.median(cpu):.0f} ms")
t = {}
for f in glob.glob(f"{w}/part_*.json"):
    for k, v in json.load(open(f))["timing_ms"].items():
        t.setdefault(k, []).append(v)
print("timing_ms medians:", {k: round(st.median(v), 1) for k, v in sorted(t.items())})
PY
