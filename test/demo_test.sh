#!/usr/bin/env bash
# test/demo_test.sh SOURCE_DIR BUILD_DIR WORK_DIR -- runs scripts/demo into
# WORK_DIR (with the tool of BUILD_DIR) and opens every file it writes:
# .vtu, .msh and .inp with meshio (the counts of the tool's summary line),
# .json with Python's json, .svg with an XML parser, .png by its signature;
# the 3D run's .vtu, .msh and .inp by their tetrahedra.
set -euo pipefail
source_dir=$1; build_dir=$2; work=$3
rm -rf "$work"
PHASEMESH_BUILD_DIR=$build_dir "$source_dir/scripts/demo" "$work" > "$work.log" 2>&1
python=/usr/bin/python3
"$python" - "$work" "$work.log" <<'PY'
import json, sys, meshio
work, log = sys.argv[1], open(sys.argv[2]).read().splitlines()
summaries = [json.loads(l) for l in log if l.startswith("{")]
assert len(summaries) == 5, summaries
mesh = summaries[0]
assert mesh["homogeneity_index"] >= 0.99 and mesh["min_angle_deg"] >= 20 and mesh["max_angle_deg"] <= 150, mesh
for name, s in zip(("ellipses484_mesh", "ellipses484", "small"), summaries):
    assert s["illegal"] == 0, s
    for ext in ("vtu", "msh", "inp"):
        m = meshio.read("%s/%s.%s" % (work, name, ext))
        counts = {}
        for b in m.cells:
            if b.type != "line":  # the .msh's boundary lines
                counts[b.type] = counts.get(b.type, 0) + len(b.data)
        assert len(m.points) == s["nodes"] and counts == {"triangle": s["triangles"], "quad": s["quads"]}, (name, ext)
assert abs(summaries[2]["elements"] - 329) <= 0.15 * 329, summaries[2]
assert summaries[3]["homogeneity_index"] >= 0.98 and summaries[3]["min_dihedral_deg"] >= 10, summaries[3]
for name, volume in (("5color_mesh", summaries[3]), ("5color", summaries[4])):
    assert volume["illegal"] == 0 and volume["homogeneity_index"] >= 0.95, volume
    for ext in ("vtu", "msh", "inp"):
        m = meshio.read("%s/%s.%s" % (work, name, ext))
        tetra = sum(len(b.data) for b in m.cells if b.type == "tetra")
        assert len(m.points) == volume["nodes"] and tetra == volume["tetrahedra"], (name, ext)
PY
for f in "$work"/*.json; do "$python" -c "import json,sys; json.load(open(sys.argv[1]))" "$f"; done
for f in "$work"/*.svg; do "$python" -c "import sys,xml.dom.minidom as m; m.parse(sys.argv[1])" "$f"; done
for f in "$work"/*.png "$work"/steps/*.png; do
  "$python" -c "import sys; assert open(sys.argv[1],'rb').read(8) == b'\x89PNG\r\n\x1a\n'" "$f"
done
[ "$(ls "$work/steps" | wc -l)" -eq 8 ]
grep -q "outputs in $work" "$work.log"
echo "demo outputs open: $(find "$work" -type f | wc -l) files"
