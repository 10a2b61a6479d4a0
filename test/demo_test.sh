#!/usr/bin/env bash
# test/demo_test.sh SOURCE_DIR BUILD_DIR WORK_DIR -- runs scripts/demo into
# WORK_DIR (with the tool of BUILD_DIR) and opens every file it writes:
# .vtu with meshio, .json with Python's json, .svg with an XML parser.
set -euo pipefail
source_dir=$1; build_dir=$2; work=$3
rm -rf "$work"
PHASEMESH_BUILD_DIR=$build_dir "$source_dir/scripts/demo" "$work" > "$work.log"
python=/usr/bin/python3
"$python" "$source_dir/test/check_mesh_files.py" "$work/small_quads.vtu" 81 quad=64
"$python" "$source_dir/test/check_mesh_files.py" "$work/small_triangles.vtu" 289 triangle=512
for f in "$work"/*.json; do "$python" -c "import json,sys; json.load(open(sys.argv[1]))" "$f"; done
for f in "$work"/*.svg; do "$python" -c "import sys,xml.dom.minidom as m; m.parse(sys.argv[1])" "$f"; done
grep -q "outputs in $work" "$work.log"
echo "demo outputs open: $(ls "$work" | wc -l) files"
