#!/usr/bin/env bash
# benchmark/compare_mesh3.sh BUILD_DIR -- section 6 of scripts/benchmark:
# auto3d and mesh3d against CGAL Mesh_3 (compare_mesh3, built in BUILD_DIR),
# one process per run, the rows in BUILD_DIR/results/compare_mesh3.jsonl and
# the tables on stdout.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$1
# OOF3D's 5color and bluegreen (its category map), a 128^3 volume of
# inclusions and a 64^3 one of thin films and specks (make_volume_3.py);
# each run is its own process (its peak memory).
mkdir -p "$build/results/volumes"
/usr/bin/python3 "$root/benchmark/make_volume_3.py" inclusions 128 "$build/results/volumes/inclusions128.json"
rows3="$build/results/compare_mesh3.jsonl"
: > "$rows3"
for v in "$root/data/oof3d/5color_stack.tif" "$root/data/oof3d/categories_bluegreen_3a387c3334.json"; do
  "$build/benchmark/compare_mesh3" auto3d "$v" >> "$rows3"
  for p in "4 1 4" "2 0.5 2" "1.5 0.35 1.5" "1 0.25 1" "1 0.1 1"; do
    # shellcheck disable=SC2086
    "$build/benchmark/compare_mesh3" mesh3 "$v" $p >> "$rows3"
  done
done
v="$build/results/volumes/inclusions128.json"
"$build/benchmark/compare_mesh3" auto3d "$v" >> "$rows3"
for p in "16 4 16" "8 2 8" "4 1 8" "4 0.5 4" "2 0.5 4"; do
  # shellcheck disable=SC2086
  "$build/benchmark/compare_mesh3" mesh3 "$v" $p >> "$rows3"
done
/usr/bin/python3 "$root/benchmark/make_volume_3.py" films 64 "$build/results/volumes/films64.json"
v="$build/results/volumes/films64.json"
"$build/benchmark/compare_mesh3" auto3d "$v" >> "$rows3"
for p in "4 1 4" "2 0.5 2" "1 0.25 2"; do
  # shellcheck disable=SC2086
  "$build/benchmark/compare_mesh3" mesh3 "$v" $p >> "$rows3"
done
# mesh3d at each Mesh_3 run's homogeneity index, and at 0.95 and 0.98.
/usr/bin/python3 - "$rows3" <<'PY' | while read -r v h; do "$build/benchmark/compare_mesh3" mesh3d "$v" "$h" >> "$rows3"; done
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
for v in dict.fromkeys(r["volume"] for r in rows):
    for h in [0.95, 0.98] + [r["homogeneity_index"] for r in rows if r["volume"] == v and r["method"] == "mesh3"]:
        print(v, repr(h))
PY
/usr/bin/python3 "$root/benchmark/compare_mesh3_table.py" "$rows3"
