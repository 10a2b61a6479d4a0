#!/usr/bin/env bash
# test/cli_test.sh TOOL DATA_DIR TEST_DIR -- the command-line tool's contract:
# a one-line JSON summary on success, files an independent reader opens, and
# on bad input a non-zero exit, exactly one line on stderr and no file left.
set -u
tool=$1; data=$2; testdir=$3
python=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0; failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAILED: $*"; }

# --- success ---------------------------------------------------------------
out=$("$tool" grid "$data/small.ppm" --nx 8 --ny 8 --size 20 20 -o "$work/g.json" -o "$work/g.vtu" -o "$work/g.svg" 2>"$work/err")
status=$?
if [ $status -eq 0 ] && [ ! -s "$work/err" ]; then ok; else bad "grid exits 0 quietly ($status: $(cat "$work/err"))"; fi
if [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] && "$python" - "$out" <<'PY'
import json, sys
s = json.loads(sys.argv[1])
assert s["nodes"] == 81 and s["elements"] == 64 and s["quads"] == 64 and s["triangles"] == 0, s
assert s["illegal"] == 0 and s["seconds"] >= 0, s
assert abs(s["homogeneity_index"] - 0.8171805556) < 1e-9 and s["below_0.9"] == 28, s
assert s["mean_shape_energy"] == 0 and s["min_angle_deg"] == 90 and s["max_angle_deg"] == 90, s
keys = ["nodes", "elements", "triangles", "quads", "illegal", "homogeneity_index", "mean_shape_energy",
        "max_shape_energy", "min_angle_deg", "max_angle_deg", "below_0.9", "seconds"]
assert list(s) == keys, list(s)
PY
then ok; else bad "grid summary: $out"; fi
if "$python" "$testdir/check_mesh_files.py" "$work/g.vtu" 81 quad=64 && \
   "$python" -c "import json,sys; j=json.load(open(sys.argv[1])); assert len(j['nodes'])==81 and j['microstructure']['size']==[20.0,20.0]" "$work/g.json" && \
   "$python" -c "import sys,xml.dom.minidom as m; m.parse(sys.argv[1])" "$work/g.svg"; then ok; else bad "output files"; fi
if [ "$(ls -A "$work" | grep -c tmp)" -eq 0 ]; then ok; else bad "temporary files left"; fi
if "$python" - "$work/g.vtu" <<'PY'
import sys, meshio
m = meshio.read(sys.argv[1])
h = m.cell_data["homogeneity"][0]
assert len(h) == 64 and abs(sum(h) / 64 - 0.8171805556) < 1e-9, sum(h)
assert set(m.cell_data) >= {"category", "homogeneity", "shape_energy"}, m.cell_data.keys()
PY
then ok; else bad "vtu cell data"; fi

# stats: OOF2's modbase against the derived per-element table
ref="$testdir/data/oof2-reference"
out=$("$tool" stats --image "$data/small_categories.pgm" --labels --skeleton "$ref/skeletons/modbase.json" --csv "$work/modbase.csv")
if "$python" - "$out" "$work/modbase.csv" "$ref/derived/modbase_elements.csv" <<'PY'
import csv, json, sys
s = json.loads(sys.argv[1])
assert s["elements"] == 64 and abs(s["homogeneity_index"] - 0.8171805556) < 1e-9 and s["below_0.9"] == 28, s
ours = list(csv.DictReader(open(sys.argv[2])))
theirs = list(csv.DictReader(open(sys.argv[3])))
assert list(ours[0]) == ["element", "area", "illegal", "homogeneity", "dominant_category", "shape_energy"]
assert len(ours) == len(theirs) == 64
for a, b in zip(ours, theirs):
    assert abs(float(a["homogeneity"]) - float(b["homogeneity"])) < 1e-9, (a, b)
    assert a["dominant_category"] == b["dominant_category"] and abs(float(a["area"]) - float(b["area"])) < 1e-9
PY
then ok; else bad "stats on modbase: $out"; fi
out=$("$tool" stats --image "$data/small_categories.pgm" --labels --skeleton "$ref/skeletons/autoskel.json")
if "$python" -c "import json,sys; s=json.loads(sys.argv[1]); assert s['elements']==329 and s['triangles']==237 and abs(s['homogeneity_index']-0.98165)<5e-6 and s['below_0.9']==25, s" "$out"; then ok; else bad "stats on autoskel: $out"; fi

# refine and snap-refine reproduce OOF2's references (geometry compared as the
# reference README says: corners rounded to 1e-9, rotated to the largest)
same_geometry() {
  "$python" - "$1" "$2" <<'PY'
import json, sys
def keys(path):
    j = json.load(open(path))
    out = []
    for e in j["elements"]:
        k = [(round(j["nodes"][n][0] * 1e9), round(j["nodes"][n][1] * 1e9)) for n in e]
        m = k.index(max(k))
        out.append(tuple(k[m:] + k[:m]))
    return sorted(out)
assert keys(sys.argv[1]) == keys(sys.argv[2]), "geometry differs"
PY
}
out=$("$tool" refine --image "$data/small_categories.pgm" --labels --skeleton "$ref/skeletons/modbase.json" --minlength 0 --alpha 0.5 -o "$work/r2.json" -o "$work/r2.vtu")
if same_geometry "$work/r2.json" "$ref/skeletons/refine_2.json" && [[ $out == *'"elements":215'* ]]; then ok; else bad "refine = refine_2: $out"; fi
out=$("$tool" refine --image "$data/small_categories.pgm" --labels --skeleton "$ref/skeletons/modbase.json" --divider trisection --minlength 0 --alpha 0.5 -o "$work/r1.json")
if same_geometry "$work/r1.json" "$ref/skeletons/refine_1.json"; then ok; else bad "refine = refine_1: $out"; fi
out=$("$tool" refine --image "$data/small_categories.pgm" --labels --skeleton "$ref/skeletons/modtriangle.json" --targets heterogeneous:0.6 --minlength 0 --alpha 0.5 -o "$work/r7.json")
if same_geometry "$work/r7.json" "$ref/skeletons/refine_7.json"; then ok; else bad "refine = refine_7: $out"; fi
out=$("$tool" snap-refine --image "$data/small_categories.pgm" --labels --skeleton "$ref/skeletons/modbase.json" --minlength 0.1 --alpha 0.5 -o "$work/s1.json")
if same_geometry "$work/s1.json" "$ref/skeletons/snaprefine_1.json"; then ok; else bad "snap-refine = snaprefine_1: $out"; fi
printf '0 5\n9\n' > "$work/selected.txt"
out=$("$tool" refine --image "$data/small_categories.pgm" --labels --skeleton "$ref/skeletons/modbase.json" --targets "selected:$work/selected.txt" --rules large -o "$work/sel.json")
if [[ $out == *'"illegal":0'* ]] && "$python" -c "import json,sys; assert len(json.load(open(sys.argv[1]))['elements']) > 64" "$work/sel.json"; then ok; else bad "refine selected: $out"; fi

# groups (issue 21): refine --targets group:NAME on periodic modgroups is OOF2's
# refine_3, and writes the groups back (the children in their parent's group:
# 368 elements); node movers take a node group; an unknown group is refused
out=$("$tool" refine --image "$data/small_categories.pgm" --labels --skeleton "$ref/periodic/modgroups.json" --targets group:elementgroup --minlength 0 --alpha 0.5 -o "$work/r3.json")
if same_geometry "$work/r3.json" "$ref/periodic/refine_3.json" && "$python" -c "import json,sys; d=json.load(open(sys.argv[1])); assert len(d['element_groups']['elementgroup']) == 368 and len(d['node_groups']['nodegroup']) == 85, d.keys()" "$work/r3.json"; then ok; else bad "refine group:elementgroup = refine_3: $out"; fi
out=$("$tool" anneal --image "$data/small_categories.pgm" --labels --skeleton "$ref/periodic/modgroups.json" --targets group:nodegroup --seed 3 -o "$work/ag.json")
if "$python" -c "
import json,sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
group = set(b['node_groups']['nodegroup'])
moved = [k for k, (p, q) in enumerate(zip(a['nodes'], b['nodes'])) if p != q]
assert moved and all(k in group for k in moved), moved
" "$work/ag.json" "$ref/periodic/modgroups.json"; then ok; else bad "anneal group:nodegroup moves only the group's nodes: $out"; fi

# node movers on OOF2's inputs with OOF2's parameters
L="--image $data/small_categories.pgm --labels"
out=$("$tool" anneal $L --skeleton "$ref/skeletons/modbase.json" --alpha 0.6 --delta 1 --iterations 5 --seed 4 -o "$work/an.json")
out2=$("$tool" anneal $L --skeleton "$ref/skeletons/modbase.json" --alpha 0.6 --delta 1 --iterations 5 --seed 4 -o "$work/an2.json")
if "$python" -c "import json,sys; s=json.loads(sys.argv[1]); assert s['homogeneity_index']>=0.83 and s['illegal']==0, s" "$out" && cmp -s "$work/an.json" "$work/an2.json"; then ok; else bad "anneal: $out"; fi
out=$("$tool" smooth $L --skeleton "$ref/skeletons/modsecond.json" --alpha 0.3 -o "$work/sm.json")
if "$python" -c "import json,sys; s=json.loads(sys.argv[1]); assert s['mean_shape_energy']<=0.07 and s['homogeneity_index']>=0.93, s" "$out"; then ok; else bad "smooth: $out"; fi
printf 'P2\n10 10\n1\n' > "$work/one10.pgm"; for k in $(seq 100); do printf '0 '; done >> "$work/one10.pgm"
out=$("$tool" fix-illegal --image "$work/one10.pgm" --skeleton "$ref/skeletons/illegal_skeleton.json" -o "$work/fixed.json")
if [[ $out == *'"illegal":0'* ]]; then ok; else bad "fix-illegal: $out"; fi
out=$("$tool" relax $L --skeleton "$ref/skeletons/modbase.json" --gamma 0.1 --iterations 2 -o "$work/rx.json")
"$tool" relax $L --skeleton "$ref/skeletons/modbase.json" --gamma 0.1 --iterations 2 -o "$work/rx2.json" >/dev/null
if [[ $out == *'"illegal":0'* ]] && cmp -s "$work/rx.json" "$work/rx2.json" && ! same_geometry "$work/rx.json" "$ref/skeletons/modbase.json"; then ok; else bad "relax: $out"; fi
out=$("$tool" snap-nodes $L --skeleton "$ref/skeletons/modbase.json" --alpha 0.9 -o "$work/sn.json")
if "$python" -c "import json,sys; s=json.loads(sys.argv[1]); assert s['homogeneity_index']>0.9, s" "$out"; then ok; else bad "snap-nodes: $out"; fi
out=$("$tool" snap-anneal $L --skeleton "$ref/skeletons/modbase.json" --alpha 0.9 --iterations 2 -o "$work/sa.json")
if "$python" -c "import json,sys; s=json.loads(sys.argv[1]); assert s['homogeneity_index']>0.9, s" "$out"; then ok; else bad "snap-anneal: $out"; fi

# topology modifiers
out=$("$tool" split-quads $L --skeleton "$ref/skeletons/modbase.json" --alpha 0.9 -o "$work/sq.json")
if same_geometry "$work/sq.json" "$ref/skeletons/splitquads.json"; then ok; else bad "split-quads = splitquads: $out"; fi
out=$("$tool" rationalize $L --skeleton "$ref/skeletons/modsecond.json" --ratio 5 --wide-angle 150 --acute-angle 30 --obtuse-angle 130 --iterations 3 --seed 1 -o "$work/ra.json")
if [[ $out == *'"illegal":0'* ]] && "$python" -c "import json,sys; s=json.loads(sys.argv[1]); assert s['elements'] < 227, s" "$out"; then ok; else bad "rationalize: $out"; fi
for cmd in merge-triangles swap-edges; do
  out=$("$tool" $cmd $L --skeleton "$ref/skeletons/modsecond.json" --seed 2 -o "$work/$cmd.json")
  if [[ $out == *'"illegal":0'* ]]; then ok; else bad "$cmd: $out"; fi
done

# FE mesh files: Gmsh 4.1 and Abaqus, read back by meshio with the element sets per category
out=$("$tool" refine $L --skeleton "$ref/skeletons/modbase.json" --minlength 0 --alpha 0.5 -o "$work/fe.msh" -o "$work/fe.inp" -o "$work/fe.json")
if "$python" "$testdir/check_mesh_files.py" "$work/fe.msh" 191 triangle=91 quad=124 && \
   "$python" "$testdir/check_mesh_files.py" "$work/fe.inp" 191 triangle=91 quad=124 && \
   "$python" - "$work/fe.msh" "$work/fe.inp" <<'PY'
import sys, meshio
msh, inp = meshio.read(sys.argv[1]), meshio.read(sys.argv[2])
def sizes(m):
    return {k: sum(len(b) for b in v) for k, v in m.cell_sets.items() if k.startswith("category_")}
a, b = sizes(msh), sizes(inp)
assert a == b and sum(a.values()) == 215 and len(a) == 8, (a, b)
sides = {"bottom", "right", "top", "left"}
assert sides <= set(inp.point_sets) and all(k.startswith("interface_") for k in set(inp.point_sets) - sides), inp.point_sets.keys()
PY
then ok; else bad "gmsh / abaqus files: $out"; fi

# FE boundaries (issue 21): periodic Auto and periodic mesh on ellipses484;
# meshio reads the line groups of the .msh; the sides add up to the domain's
# sides, the interfaces to the lengths measured independently on the .vtu's
# elements and categories; $Periodic ties each right/top node to its
# left/bottom partner; the .inp has the same sets and one-node partner sets.
for job in auto mesh; do
out=$("$tool" "$job" "$data/ellipses484.png" --periodic xy -o "$work/pa.msh" -o "$work/pa.vtu" -o "$work/pa.inp" -o "$work/pa.json")
if "$python" - "$work/pa.msh" "$work/pa.vtu" "$work/pa.inp" "$work/pa.json" <<'PY'
import json, math, sys, meshio
msh, vtu, inp = meshio.read(sys.argv[1]), meshio.read(sys.argv[2]), meshio.read(sys.argv[3])
W, H = json.load(open(sys.argv[4]))["microstructure"]["size"]
pts = msh.points
def length(e):
    return math.dist(pts[e[0]][:2], pts[e[1]][:2])
tag_name = {int(v[0]): k for k, v in msh.field_data.items() if int(v[1]) == 1}
lines = {}
for block, tags in zip(msh.cells, msh.cell_data["gmsh:physical"]):
    if block.type != "line":
        continue
    for e, t in zip(block.data, tags):
        lines[tag_name[int(t)]] = lines.get(tag_name[int(t)], 0.0) + length(e)
for side, expected in (("bottom", W), ("top", W), ("left", H), ("right", H)):
    assert abs(lines[side] - expected) <= 1e-9 * expected, (side, lines[side], expected)
# interfaces measured on the .vtu: edges shared by elements of two categories
edges = {}
for block, cats in zip(vtu.cells, vtu.cell_data["category"]):
    if block.type == "line":
        continue
    for cell, c in zip(block.data, cats):
        for k in range(len(cell)):
            a, b = int(cell[k]), int(cell[(k + 1) % len(cell)])
            edges.setdefault((min(a, b), max(a, b)), []).append(int(c))
measured = {}
for (a, b), cs in edges.items():
    if len(cs) == 2 and cs[0] != cs[1] and min(cs) >= 0:
        name = "interface_%d_%d" % (min(cs), max(cs))
        measured[name] = measured.get(name, 0.0) + math.dist(vtu.points[a][:2], vtu.points[b][:2])
assert measured and set(measured) == set(k for k in lines if k.startswith("interface_")), (sorted(measured), sorted(lines))
for k, v in measured.items():
    assert abs(lines[k] - v) <= 1e-9 * v, (k, lines[k], v)
# the .vtu's own boundary lines say the same, and its partner field points across the seams
vlines = {}
for block, kinds, pairs in zip(vtu.cells, vtu.cell_data["boundary"], vtu.cell_data["interface"]):
    if block.type != "line":
        continue
    for e, kind, ab in zip(block.data, kinds, pairs):
        name = ("bottom", "right", "top", "left")[kind] if kind < 4 else "interface_%d_%d" % (ab[0], ab[1])
        vlines[name] = vlines.get(name, 0.0) + math.dist(vtu.points[e[0]][:2], vtu.points[e[1]][:2])
assert set(vlines) == set(lines) and all(abs(vlines[k] - lines[k]) <= 1e-9 * lines[k] for k in lines), (vlines, lines)
partner = vtu.point_data["partner"]
assert sum(1 for p in partner if p >= 0) == len(set(i for pair in json.load(open(sys.argv[4]))["partners"] for i in pair))
for i, p in enumerate(partner):
    if p >= 0:
        d = vtu.points[i] - vtu.points[int(p)]
        assert (abs(abs(d[0]) - W) < 1e-9 and abs(d[1]) < 1e-9) or (abs(d[0]) < 1e-9 and abs(abs(d[1]) - H) < 1e-9), (i, p, d)
links = msh.gmsh_periodic
assert len(links) == 2, links
for dim, (slave, master), affine, pairs in links:
    shift = (affine[3], affine[7])
    assert shift in ((W, 0.0), (0.0, H)), shift
    for s, m in pairs:
        assert abs(pts[s][0] - pts[m][0] - shift[0]) < 1e-12 and abs(pts[s][1] - pts[m][1] - shift[1]) < 1e-12, (s, m)
partners = json.load(open(sys.argv[4]))["partners"]
assert sum(len(p) for _, _, _, p in links) == len(partners) - 2, (len(partners),)  # the two corner diagonals are not seam links
assert set(inp.point_sets) >= set(lines), (sorted(inp.point_sets), sorted(lines))
ties = [k for k in inp.point_sets if k.startswith("partner_")]
groups = json.load(open(sys.argv[4]))["partner_groups"]
assert len(ties) == 2 * sum(len(g) - 1 for g in groups), (len(ties), groups)
for k in range(1, len(ties) // 2 + 1):
    s, m = inp.point_sets["partner_%d_slave" % k], inp.point_sets["partner_%d_master" % k]
    assert len(s) == 1 and len(m) == 1
    d = inp.points[s[0]] - inp.points[m[0]]
    assert min(abs(d[0]), abs(abs(d[0]) - W)) < 1e-9 and min(abs(d[1]), abs(abs(d[1]) - H)) < 1e-9, d
# every element face of the side surfaces (Abaqus S_k: nodes k and k + 1) lies on its side
elements, faces, mode = {}, {}, ""
for l in open(sys.argv[3]).read().splitlines():
    if l.startswith("*"):
        mode = l
        if l.startswith("*Surface"):
            faces[l.split("name=")[1]] = []
    elif mode.startswith("*Element"):
        a = [int(x) for x in l.split(",")]
        elements[a[0]] = a[1:]
    elif mode.startswith("*Surface"):
        e, f = l.split(",")
        faces[mode.split("name=")[1]].append((int(e), int(f.strip()[1:])))
ids = {int(k): i for i, k in enumerate(sorted(int(x) for x in range(1, len(inp.points) + 1)))}
on = {"left": lambda p: p[0] == 0, "right": lambda p: p[0] == W, "bottom": lambda p: p[1] == 0, "top": lambda p: p[1] == H}
for side, test in on.items():
    for e, f in faces[side]:
        n = elements[e]
        assert test(inp.points[ids[n[f - 1]]]) and test(inp.points[ids[n[f % len(n)]]]), (side, e, f)
assert sum(len(faces[k]) for k in on) == sum(1 for b in msh.cells if b.type == "line" for _ in b.data) - sum(
    1 for b, t in zip(msh.cells, msh.cell_data["gmsh:physical"]) if b.type == "line" for x in t if tag_name[int(x)].startswith("interface_"))
PY
then ok; else bad "FE boundaries and periodic links of $job: $out"; fi
done

# auto: OOF2's CHK6, every format read back by meshio (elements per category), step pictures
out=$("$tool" auto "$data/small.ppm" --size 20 20 --units pixel --maxscale 150 --minscale 10 --threshold 0.9 \
      -o "$work/auto.json" -o "$work/auto.msh" -o "$work/auto.inp" -o "$work/auto.vtu" -o "$work/auto.png" -o "$work/auto.svg")
if "$python" - "$out" "$work" <<'PY'
import json, sys, meshio
s = json.loads(sys.argv[1]); work = sys.argv[2]
assert abs(s["elements"] - 329) <= 0.15 * 329 and s["homogeneity_index"] >= 0.97 and s["illegal"] == 0, s
cells = {"triangle": s["triangles"], "quad": s["quads"]}
sets = None
for ext in ("msh", "inp", "vtu"):
    m = meshio.read(work + "/auto." + ext)
    assert len(m.points) == s["nodes"], (ext, len(m.points))
    counts = {}
    for b in m.cells:
        if b.type != "line":  # the .msh's boundary lines
            counts[b.type] = counts.get(b.type, 0) + len(b.data)
    assert counts == cells, (ext, counts, cells)
    if ext == "vtu":
        per = {}
        for c in [c for b, block in zip(m.cells, m.cell_data["category"]) if b.type != "line" for c in block]:
            per[int(c)] = per.get(int(c), 0) + 1
        per = {"category_%d" % k: v for k, v in per.items()}
    else:
        per = {k: sum(len(b) for b in v) for k, v in m.cell_sets.items() if k.startswith("category_")}
    per = {k: v for k, v in per.items() if v}
    assert sets is None or per == sets, (ext, per, sets)
    sets = per
assert sum(sets.values()) == s["elements"], sets
assert open(work + "/auto.png", "rb").read(8) == b"\x89PNG\r\n\x1a\n"
PY
then ok; else bad "auto CHK6 / formats: $out"; fi
mkdir "$work/steps"
out=$("$tool" auto "$data/ellipses484.png" --step-pictures "$work/steps" --picture-width 200 --progress no -o "$work/e.json")
if [ "$(ls "$work/steps" | tr '\n' ' ')" = "01-grid.png 02-refine.png 03-refine.png 04-snap-refine.png 05-rationalize.png 06-pin.png 07-smooth.png 08-unpin.png " ]; then ok; else bad "auto step pictures: $(ls "$work/steps")"; fi
err=$("$tool" auto "$data/small.ppm" --progress yes -o "$work/p.json" 2>&1 >/dev/null)
if [ "$(printf '%s\n' "$err" | grep -c '^phasemesh: ')" -eq 8 ]; then ok; else bad "auto progress lines: $err"; fi

# mesh: the target and the angle floor in the summary, every format read back, progress lines
out=$("$tool" mesh "$data/two_circles.png" --homogeneity 0.995 --max-size 12 -o "$work/mesh.json" -o "$work/mesh.msh" \
      -o "$work/mesh.vtu" -o "$work/mesh.inp" -o "$work/mesh.png")
if "$python" - "$out" "$work" <<'PY'
import json, sys, meshio
s = json.loads(sys.argv[1])
assert s["homogeneity_index"] >= 0.995 and s["min_angle_deg"] >= 20 and s["max_angle_deg"] <= 150, s
assert s["illegal"] == 0 and s["quads"] > 0 and s["elements"] == s["triangles"] + s["quads"], s
j = json.load(open(sys.argv[2] + "/mesh.json"))
assert len(j["elements"]) == s["elements"] and len(j["nodes"]) == s["nodes"]
for ext in ("msh", "vtu", "inp"):
    m = meshio.read(sys.argv[2] + "/mesh." + ext)
    assert sum(len(c.data) for c in m.cells if c.type in ("triangle", "quad")) == s["elements"], ext
PY
then ok; else bad "mesh summary / formats: $out"; fi
out=$("$tool" mesh "$data/composition.png" --homogeneity 1 --no-quads -o "$work/tri.json")
if "$python" -c "import json,sys; s=json.loads(sys.argv[1]); assert s['quads']==0 and s['homogeneity_index']>=1-1e-12 and s['min_angle_deg']>=20, s" "$out"; then ok; else bad "mesh --no-quads at 1: $out"; fi
err=$("$tool" mesh "$data/small.ppm" --progress yes -o "$work/mp.json" 2>&1 >/dev/null)
if [ "$(printf '%s\n' "$err" | grep -c '^phasemesh: ')" -ge 4 ]; then ok; else bad "mesh progress lines: $err"; fi

out=$("$tool" grid "$data/small_categories.pgm" --labels --nx 6 --ny 6 --size 5 5 --triangles moderate -o "$work/t.vtu")
if "$python" "$testdir/check_mesh_files.py" "$work/t.vtu" 49 triangle=72; then ok; else bad "triangle grid: $out"; fi
out=$("$tool" grid "$data/K1_small.pgm" --threshold-grey 128 --nx 3 --ny 2 --triangles anarchic -o "$work/k.json")
if [ $? -eq 0 ] && [[ $out == *'"elements":12'* ]]; then ok; else bad "threshold grid: $out"; fi

out=$("$tool" grid "$data/small.ppm" --nx 8 --ny 8 --size 20 20 --periodic xy -o "$work/p.json")
if "$python" -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['periodicity']=={'left_right':True,'top_bottom':True} and len(d['partners'])==20 and len(d['partner_groups'])==15, d.get('partners')" "$work/p.json"; then ok; else bad "periodic grid: $out"; fi

if "$tool" --help | grep -q grid && "$tool" grid --help | grep -q -- --triangles; then ok; else bad "--help"; fi
if "$tool" --version | grep -q '^[0-9]'; then ok; else bad "--version"; fi

# --- refusals: non-zero, one line on stderr, nothing written --------------
printf 'hello\n' > "$work/text.png"
: > "$work/empty.png"
head -c 3000 "$data/small.ppm" > "$work/truncated.ppm"
head -c 200 "$data/composition.png" > "$work/truncated.png"
printf 'P5\n0 0\n255\n' > "$work/zero.pgm"
printf 'GIF89a\001\000\001\000' > "$work/image.gif"
mkdir "$work/out"
refuse() {
  local what=$1; shift
  "$tool" "$@" >"$work/stdout" 2>"$work/stderr"
  local status=$?
  local lines; lines=$(wc -l <"$work/stderr")
  local left; left=$(ls -A "$work/out" | wc -l)
  if [ $status -ne 0 ] && [ "$lines" -eq 1 ] && [ "$left" -eq 0 ] && [ ! -s "$work/stdout" ]; then
    ok
  else
    bad "$what: status $status, $lines stderr lines, $left files left: $(cat "$work/stderr")"
  fi
  rm -rf "$work/out"/* "$work/out"/.[!.]* 2>/dev/null
}
o="$work/out/m.json"
refuse "missing image" grid "$work/nope.png" --nx 2 --ny 2 -o "$o"
refuse "image is a folder" grid "$work" --nx 2 --ny 2 -o "$o"
refuse "empty file" grid "$work/empty.png" --nx 2 --ny 2 -o "$o"
refuse "text named .png" grid "$work/text.png" --nx 2 --ny 2 -o "$o"
refuse "truncated PPM" grid "$work/truncated.ppm" --nx 2 --ny 2 -o "$o"
refuse "truncated PNG" grid "$work/truncated.png" --nx 2 --ny 2 -o "$o"
refuse "0x0 image" grid "$work/zero.pgm" --nx 2 --ny 2 -o "$o"
refuse "unsupported format" grid "$work/image.gif" --nx 2 --ny 2 -o "$o"
refuse "zero elements" grid "$data/small.ppm" --nx 0 --ny 2 -o "$o"
refuse "negative elements" grid "$data/small.ppm" --nx -3 --ny 2 -o "$o"
refuse "non-numeric elements" grid "$data/small.ppm" --nx abc --ny 2 -o "$o"
refuse "too many elements" grid "$data/small.ppm" --nx 100000 --ny 100000 -o "$o"
refuse "unknown element group" refine --image "$data/small_categories.pgm" --labels --skeleton "$ref/periodic/modgroups.json" --targets group:nosuch -o "$o"
refuse "unknown periodicity" grid "$data/small.ppm" --nx 2 --ny 2 --periodic z -o "$o"
refuse "zero size" grid "$data/small.ppm" --nx 2 --ny 2 --size 0 5 -o "$o"
refuse "negative size" grid "$data/small.ppm" --nx 2 --ny 2 --size -1 5 -o "$o"
refuse "nan size" grid "$data/small.ppm" --nx 2 --ny 2 --size nan 5 -o "$o"
refuse "infinite size" grid "$data/small.ppm" --nx 2 --ny 2 --size inf 5 -o "$o"
refuse "one size" grid "$data/small.ppm" --nx 2 --ny 2 --size 5 -o "$o"
refuse "unknown arrangement" grid "$data/small.ppm" --nx 2 --ny 2 --triangles sideways -o "$o"
refuse "unknown extension" grid "$data/small.ppm" --nx 2 --ny 2 -o "$work/out/m.xyz"
refuse "one bad of two outputs" grid "$data/small.ppm" --nx 2 --ny 2 -o "$o" -o "$work/out/m.xyz"
refuse "same output twice" grid "$data/small.ppm" --nx 2 --ny 2 -o "$o" -o "$o"
refuse "missing output folder" grid "$data/small.ppm" --nx 2 --ny 2 -o "$work/out/none/m.json"
refuse "no output" grid "$data/small.ppm" --nx 2 --ny 2
refuse "labels on a colour image" grid "$data/small.ppm" --labels --nx 2 --ny 2 -o "$o"
refuse "labels and threshold" grid "$data/K1_small.pgm" --labels --threshold-grey 9 --nx 2 --ny 2 -o "$o"
refuse "unknown option" grid "$data/small.ppm" --nx 2 --ny 2 --frobnicate -o "$o"
refuse "unknown subcommand" frobnicate -o "$o"
refuse "no subcommand"
refuse "stats: image of another size" stats --image "$data/small.ppm" --skeleton "$ref/skeletons/illegal_skeleton.json" --csv "$work/out/s.csv"
refuse "stats: missing skeleton" stats --image "$data/small.ppm" --skeleton "$work/none.json" --csv "$work/out/s.csv"
refuse "stats: skeleton is not JSON" stats --image "$data/small.ppm" --skeleton "$data/small.ppm" --csv "$work/out/s.csv"
refuse "stats: csv extension" stats --image "$data/small.ppm" --skeleton "$ref/skeletons/modbase.json" --csv "$work/out/s.txt"
refuse "stats: --size is the file's" stats --image "$data/small.ppm" --size 3 3 --skeleton "$ref/skeletons/modbase.json"
refuse "stats: no skeleton" stats --image "$data/small.ppm"
m="$ref/skeletons/modbase.json"
printf '0 x\n' > "$work/bad_selection.txt"
refuse "refine: unknown targets" refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --targets plenty -o "$o"
refuse "refine: threshold not a number" refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --targets heterogeneous:high -o "$o"
refuse "refine: threshold nan" refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --targets heterogeneous:nan -o "$o"
refuse "refine: selection file missing" refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --targets "selected:$work/none.txt" -o "$o"
refuse "refine: selection not indices" refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --targets "selected:$work/bad_selection.txt" -o "$o"
refuse "refine: unknown divider" refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --divider halves -o "$o"
refuse "refine: unknown rules" refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --rules medium -o "$o"
refuse "refine: alpha above 1" refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --alpha 2 -o "$o"
refuse "refine: negative minlength" refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --minlength -1 -o "$o"
refuse "refine: image of another size" refine --image "$data/composition.png" --skeleton "$m" -o "$o"
refuse "snap-refine: no divider option" snap-refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --divider bisection -o "$o"
refuse "anneal: unknown criterion" anneal $L --skeleton "$m" --criterion greedy -o "$o"
refuse "anneal: unknown targets" anneal $L --skeleton "$m" --targets some -o "$o"
refuse "anneal: alpha below 0" anneal $L --skeleton "$m" --alpha -0.5 -o "$o"
refuse "anneal: zero delta" anneal $L --skeleton "$m" --delta 0 -o "$o"
refuse "anneal: negative temperature" anneal $L --skeleton "$m" --temperature -1 -o "$o"
refuse "anneal: negative iterations" anneal $L --skeleton "$m" --iterations -2 -o "$o"
refuse "anneal: too many iterations" anneal $L --skeleton "$m" --iterations 1000000 -o "$o"
refuse "smooth: node out of range" smooth $L --skeleton "$m" --targets "selected-nodes:$work/bad_selection.txt" -o "$o"
refuse "fix-illegal: no criterion option" fix-illegal $L --skeleton "$m" --criterion unconditional -o "$o"
refuse "relax: no criterion option" relax $L --skeleton "$m" --criterion unconditional -o "$o"
refuse "relax: alpha above 1" relax $L --skeleton "$m" --alpha 1.5 -o "$o"
refuse "relax: too many iterations" relax $L --skeleton "$m" --iterations 1000000 -o "$o"
refuse "split-quads: unknown method" split-quads $L --skeleton "$m" --method guess -o "$o"
refuse "swap-edges: unknown targets" swap-edges $L --skeleton "$m" --targets most -o "$o"
refuse "merge-triangles: alpha nan" merge-triangles $L --skeleton "$m" --alpha nan -o "$o"
refuse "rationalize: obtuse angle out of range" rationalize $L --skeleton "$m" --obtuse-angle 200 -o "$o"
refuse "rationalize: ratio below 1" rationalize $L --skeleton "$m" --ratio 0.5 -o "$o"
refuse "rationalize: unknown method" rationalize $L --skeleton "$m" --method guess -o "$o"
refuse "auto: minscale above maxscale" auto "$data/small.ppm" --maxscale 5 --minscale 10 -o "$o"
refuse "auto: zero maxscale" auto "$data/small.ppm" --maxscale 0 -o "$o"
refuse "auto: nan minscale" auto "$data/small.ppm" --minscale nan -o "$o"
refuse "auto: minscale below 1/16 pixel" auto "$data/small.ppm" --maxscale 10 --minscale 0.01 -o "$o"
refuse "auto: threshold above 1" auto "$data/small.ppm" --threshold 1.5 -o "$o"
refuse "auto: threshold 0" auto "$data/small.ppm" --threshold 0 -o "$o"
refuse "auto: unknown units" auto "$data/small.ppm" --units inches -o "$o"
refuse "auto: step pictures folder missing" auto "$data/small.ppm" --step-pictures "$work/nowhere" -o "$o"
refuse "auto: bad picture width" auto "$data/small.ppm" --picture-width 0 -o "$work/out/m.png"
# corrupt files of our own: huge declared sizes, short data, NaN and out-of-range values in skeletons
printf 'P5\n60000 60000\n255\n' > "$work/huge.pgm"
printf 'P6\n4 4\n255\nabc' > "$work/short.ppm"
printf 'P2\n2 2\n255\n1 2 -3 4\n' > "$work/negative.pgm"
printf 'II*\000' > "$work/magic_only.tif"
"$python" - "$m" "$work" <<'PY'
import json, sys
base = json.load(open(sys.argv[1])); work = sys.argv[2]
def write(name, change):
    j = json.loads(json.dumps(base)); change(j)
    open(work + "/" + name, "w").write(json.dumps(j).replace("1e999", "NaN"))
write("nan_node.json", lambda j: j["nodes"].__setitem__(3, [1e999, 0.0]))
write("index_out_of_range.json", lambda j: j["elements"].__setitem__(0, [0, 1, 10, 9999]))
write("negative_index.json", lambda j: j["elements"].__setitem__(0, [0, -1, 10, 9]))
write("negative_size.json", lambda j: j["microstructure"].__setitem__("size", [-20, 20]))
write("zero_pixels.json", lambda j: j["microstructure"].__setitem__("isize", [0, 150]))
write("pentagon.json", lambda j: j["elements"].__setitem__(0, [0, 1, 2, 10, 9]))
open(work + "/truncated.json", "w").write(open(sys.argv[1]).read()[:500])
PY
refuse "image declaring 3.6 G pixels in 19 bytes" grid "$work/huge.pgm" --nx 2 --ny 2 -o "$o"
refuse "PPM with short data" grid "$work/short.ppm" --nx 2 --ny 2 -o "$o"
refuse "PGM with a negative sample" grid "$work/negative.pgm" --nx 2 --ny 2 -o "$o"
refuse "TIFF magic only" grid "$work/magic_only.tif" --nx 2 --ny 2 -o "$o"
refuse "auto: corrupt image" auto "$work/truncated.png" -o "$o"
for bad in nan_node index_out_of_range negative_index negative_size zero_pixels pentagon truncated; do
  refuse "skeleton file: $bad" stats --image "$data/small_categories.pgm" --labels --skeleton "$work/$bad.json"
  refuse "refine of skeleton file: $bad" refine --image "$data/small_categories.pgm" --labels --skeleton "$work/$bad.json" -o "$o"
done
refuse "refine: threshold above 1" refine --image "$data/small_categories.pgm" --labels --skeleton "$m" --targets heterogeneous:1.5 -o "$o"
refuse "smooth: threshold 0" smooth $L --skeleton "$m" --targets heterogeneous:0 -o "$o"
refuse "grid: option value missing" grid "$data/small.ppm" --nx -o "$o"
refuse "auto: unknown option" auto "$data/small.ppm" --minscale 5 --finescale 2 -o "$o"
refuse "auto: negative threshold" auto "$data/small.ppm" --threshold -0.2 -o "$o"
refuse "mesh: homogeneity above 1" mesh "$data/small.ppm" --homogeneity 1.5 -o "$o"
refuse "mesh: homogeneity 0" mesh "$data/small.ppm" --homogeneity 0 -o "$o"
refuse "mesh: angle above 20.5" mesh "$data/small.ppm" --min-angle 30 -o "$o"
refuse "mesh: negative max size" mesh "$data/small.ppm" --max-size -2 -o "$o"
refuse "mesh: max size too small" mesh "$data/small.ppm" --max-size 0.001 -o "$o"
refuse "mesh: unknown units" mesh "$data/small.ppm" --units inches -o "$o"
refuse "unknown svg fill" grid "$data/small.ppm" --nx 2 --ny 2 -o "$work/out/m.svg" --svg-fill plaid

# --- inputs and outputs a user can trust ---------------------------------
# Skeleton files that are not skeletons are refused on entry, by every subcommand.
"$python" - "$m" "$work" <<'PY'
import json, sys
base = json.load(open(sys.argv[1])); work = sys.argv[2]
for key in ("point_boundaries", "edge_boundaries"): base.pop(key)
def write(name, change):
    j = json.loads(json.dumps(base)); change(j); json.dump(j, open(work + "/" + name, "w"))
write("unused_node.json", lambda j: j["nodes"].append([10.5, 10.5]))
write("hole.json", lambda j: j["elements"].pop(27))
def overlap(j):
    n = len(j["nodes"]); j["nodes"] += [[7.5, 7.5], [12.5, 7.5], [12.5, 12.5], [7.5, 12.5]]
    j["elements"].append([n, n + 1, n + 2, n + 3])
write("overlap.json", overlap)
write("no_element.json", lambda j: (j.__setitem__("elements", []), j.__setitem__("nodes", [])))
PY
for bad in unused_node hole overlap no_element; do
  refuse "skeleton that is not one: $bad (stats)" stats --image "$data/small_categories.pgm" --labels --skeleton "$work/$bad.json"
  refuse "skeleton that is not one: $bad (relax)" relax --image "$data/small_categories.pgm" --labels --skeleton "$work/$bad.json" -o "$o"
  if grep -q "not a skeleton" "$work/stderr"; then ok; else bad "$bad: message $(cat "$work/stderr")"; fi
done
# Bounded work.
refuse "anneal: delta far wider than the image" anneal $L --skeleton "$m" --delta 1e7 -o "$o"
refuse "anneal: delta 1e19" anneal $L --skeleton "$m" --delta 1e19 -o "$o"
refuse "reading limit" grid "$data/small.ppm" --max-pixels 1000 --nx 2 --ny 2 -o "$o"
if grep -q "22500 pixels.*--max-pixels" "$work/stderr"; then ok; else bad "reading limit message: $(cat "$work/stderr")"; fi
{ printf 'P5\n1 20000\n255\n'; head -c 20000 /dev/zero | tr '\0' '\377' | head -c 10000; head -c 10000 /dev/zero; } > "$work/thin.pgm"
out=$("$tool" auto "$work/thin.pgm" -o "$work/thin.json" 2>"$work/err")
if "$python" -c "import json,sys; s=json.loads(sys.argv[1]); assert 0 < s['elements'] < 20000, s" "$out"; then ok; else bad "auto on 1 x 20000: $out $(cat "$work/err")"; fi
# Extreme physical sizes and grey thresholds, in the user's terms.
refuse "size 1e155" grid "$data/small.ppm" --nx 2 --ny 2 --size 1e155 1e155 -o "$o"
refuse "size 1e-170" grid "$data/small.ppm" --nx 2 --ny 2 --size 1e-170 1e-170 -o "$o"
refuse "threshold above every grey value" grid "$data/K1_small.pgm" --threshold-grey 256 --nx 2 --ny 2 -o "$o"
if grep -q "one phase" "$work/stderr"; then ok; else bad "threshold message: $(cat "$work/stderr")"; fi
refuse "/proc file" grid /proc/self/status --nx 2 --ny 2 -o "$o"
if grep -q "unsupported image format" "$work/stderr"; then ok; else bad "/proc message: $(cat "$work/stderr")"; fi
# TIFF samples are the numbers SampleFormat says: a signed label -5 is refused.
"$python" - "$work/signed.tif" <<'PY'
import struct, sys
values = [-5, 0, 7, 7, 0, -5]
data = struct.pack("<6h", *values)
tags = [(256, 3, 3), (257, 3, 2), (258, 3, 16), (259, 3, 1), (262, 3, 1), (273, 4, 0), (277, 3, 1),
        (278, 3, 2), (279, 4, len(data)), (339, 3, 2)]
ifd_size = 2 + 12 * len(tags) + 4
offset = 8 + ifd_size
out = bytearray(b"II*\0" + struct.pack("<I", 8) + struct.pack("<H", len(tags)))
for tag, kind, value in tags:
    if tag == 273: value = offset
    out += struct.pack("<HHI", tag, kind, 1) + (struct.pack("<HH", value, 0) if kind == 3 else struct.pack("<I", value))
out += struct.pack("<I", 0) + data
open(sys.argv[1], "wb").write(out)
PY
refuse "signed TIFF label" grid "$work/signed.tif" --labels --nx 2 --ny 2 -o "$o"
if grep -q -- "-5 at pixel (0, 0)" "$work/stderr"; then ok; else bad "signed TIFF message: $(cat "$work/stderr")"; fi
out=$("$tool" grid "$work/signed.tif" --nx 1 --ny 1 -o "$work/signed.json" 2>"$work/err")
if [[ $out == *'"elements":1'* ]]; then ok; else bad "signed TIFF as colours: $out $(cat "$work/err")"; fi
# A skeleton file's own size is checked like --size.
"$python" -c "
import json, sys
j = json.load(open(sys.argv[1])); j['microstructure']['size'] = [1e155, 1e155]
j['nodes'] = [[x * 1e155 / 20, y * 1e155 / 20] for x, y in j['nodes']]
json.dump(j, open(sys.argv[2], 'w'))" "$m" "$work/huge_size.json"
refuse "skeleton file of size 1e155" stats --image "$data/small_categories.pgm" --labels --skeleton "$work/huge_size.json"
if grep -q "\[1e-30, 1e+30\]" "$work/stderr"; then ok; else bad "size message: $(cat "$work/stderr")"; fi
# Out of memory says what ran out.
# (not under AddressSanitizer, which reserves terabytes of address space)
if ! ldd "$tool" 2>/dev/null | grep -q libasan; then
  (ulimit -v 400000; "$tool" grid "$data/big.png" --nx 3000 --ny 3000 -o "$o") >"$work/stdout" 2>"$work/err"; st=$?
  if [ $st -eq 1 ] && [ "$(wc -l <"$work/err")" -eq 1 ] && grep -q "out of memory" "$work/err" && [ -z "$(ls -A "$work/out")" ]; then ok
  else bad "out of memory: status $st: $(cat "$work/err")"; fi
fi
# Outputs: never an input, never the same file twice, modes kept, all or nothing.
keep="$work/keep"; mkdir -p "$keep"
cp "$data/two_circles.png" "$keep/e.png"
"$tool" grid "$keep/e.png" --nx 3 --ny 3 -o "$keep/a.json" -o "$keep/a.vtu" >/dev/null
chmod 600 "$keep/a.json"
ln -s a.json "$keep/link.json"
snapshot() { (cd "$keep" && for f in $(ls -A | sort); do printf '%s %s ' "$f" "$(stat -c %a "$f")"; [ -L "$f" ] || sha256sum < "$f"; echo; done); }
before=$(snapshot)
unchanged() {
  if [ "$(snapshot)" = "$before" ]; then ok; else bad "$1: the folder changed: $(ls -A "$keep")"; fi
}
"$tool" auto "$keep/e.png" -o "$keep/e.png" >/dev/null 2>"$work/err"; st=$?
if [ $st -ne 0 ] && grep -q "is the input" "$work/err"; then ok; else bad "output is the input: $st $(cat "$work/err")"; fi
unchanged "output is the input"
"$tool" grid "$keep/e.png" --nx 2 --ny 2 -o "$keep/a.json" -o "$keep/link.json" >/dev/null 2>"$work/err"; st=$?
if [ $st -ne 0 ] && grep -q "same file" "$work/err"; then ok; else bad "link to another output: $st $(cat "$work/err")"; fi
unchanged "link to another output"
"$tool" stats --image "$keep/e.png" --skeleton "$keep/a.json" --csv "$keep/link.json" >/dev/null 2>"$work/err"; st=$?
if [ $st -ne 0 ]; then ok; else bad "stats csv over its skeleton"; fi
unchanged "stats csv over its skeleton"
"$tool" grid "$keep/e.png" --nx 5 --ny 5 -o "$keep/link.json" >/dev/null
if [ -L "$keep/link.json" ] && [ "$(stat -c %a "$keep/a.json")" = 600 ] && grep -q '"isize"' "$keep/a.json"; then ok; else bad "write through a link, mode kept"; fi
"$tool" grid "$keep/e.png" --nx 3 --ny 3 -o "$keep/a.json" >/dev/null
before=$(snapshot)
# A signal during writing leaves the old files and no temporary.
"$tool" grid "$data/ellipses484.png" --nx 1000 --ny 1000 -o "$keep/a.json" -o "$keep/a.vtu" -o "$keep/a.msh" >/dev/null 2>&1 &
pid=$!
for i in $(seq 1 100); do ls -A "$keep" | grep -q '\.tmp' && break; sleep 0.05; done
kill -TERM $pid; wait $pid; st=$?
if [ $st -ne 0 ] && [ "$(ls -A "$keep" | grep -c tmp)" -eq 0 ]; then ok; else bad "SIGTERM: status $st, left $(ls -A "$keep")"; fi
unchanged "SIGTERM while writing"
# Two runs to the same paths at once leave one run's whole set.
"$tool" grid "$keep/e.png" --nx 40 --ny 40 -o "$keep/a.json" -o "$keep/a.vtu" >/dev/null &
"$tool" grid "$keep/e.png" --nx 41 --ny 41 -o "$keep/a.json" -o "$keep/a.vtu" >/dev/null
wait
if "$python" - "$keep/a.json" "$keep/a.vtu" <<'PY'
import json, sys, re
n = len(json.load(open(sys.argv[1]))["nodes"])
m = int(re.search(r'NumberOfPoints="(\d+)"', open(sys.argv[2]).read()).group(1))
assert n == m and n in (41 * 41, 42 * 42), (n, m)
PY
then ok; else bad "concurrent runs mixed their outputs"; fi

# --- 3D: grid3d, refine3d, the movers, rationalize3d, auto3d, mesh3d, stats3d
v3="$data/oof3d/5color_stack.tif"
out=$("$tool" grid3d "$v3" --nx 4 --ny 4 --nz 4 -o "$work/g3.json" -o "$work/g3.vtu" -o "$work/g3.msh" -o "$work/g3.inp" 2>"$work/err")
if [ $? -eq 0 ] && [ ! -s "$work/err" ] && "$python" - "$out" <<'PY'
import json, sys
s = json.loads(sys.argv[1])
assert s["nodes"] == 125 and s["tetrahedra"] == 320 and s["illegal"] == 0, s
assert abs(s["min_dihedral_deg"] - 54.7356103172) < 1e-9 and abs(s["max_dihedral_deg"] - 90) < 1e-9, s
PY
then ok; else bad "grid3d: $out $(cat "$work/err")"; fi
if "$python" "$testdir/check_mesh_files.py" "$work/g3.vtu" 125 tetra=320 && \
   "$python" "$testdir/check_mesh_files.py" "$work/g3.msh" 125 tetra=320 triangle=192 && \
   "$python" "$testdir/check_mesh_files.py" "$work/g3.inp" 125 tetra=320 && \
   "$python" - "$work/g3.msh" "$work/g3.inp" "$work/g3.vtu" <<'PY'
import sys, meshio
msh, inp, vtu = (meshio.read(p) for p in sys.argv[1:])
assert {"category_0", "category_4", "Xmin", "Zmax"} <= set(msh.field_data), msh.field_data.keys()
assert {"category_0", "category_4"} <= set(inp.cell_sets) and {"Xmin", "Zmax"} <= set(inp.point_sets), inp.point_sets.keys()
assert len(inp.point_sets["Xmin"]) == 25
assert set(vtu.cell_data) >= {"category", "homogeneity", "shape_energy"}, vtu.cell_data.keys()
PY
then ok; else bad "3D output files"; fi
out=$("$tool" refine3d --volume "$data/oof3d/5color_slices" --skeleton "$work/g3.json" --targets heterogeneous:0.9 \
      -o "$work/r3.json" -o "$work/r3.vtu" 2>"$work/err")
if [ $? -eq 0 ] && "$python" - "$out" <<'PY'
import json, sys
s = json.loads(sys.argv[1])
assert s["nodes"] == 485 and s["tetrahedra"] == 1939 and s["illegal"] == 0, s
assert s["homogeneity_index"] > 0.91, s
PY
then ok; else bad "refine3d: $out $(cat "$work/err")"; fi
if "$python" "$testdir/check_mesh_files.py" "$work/r3.vtu" 485 tetra=1939; then ok; else bad "refine3d output"; fi
out=$("$tool" snap-refine3d --volume "$data/oof3d/5color_stack.tif" --skeleton "$work/g3.json" --targets heterogeneous:0.9 \
      --min-distance 0.01 -o "$work/s3.json" 2>"$work/err")
if [ $? -eq 0 ] && "$python" - "$out" <<'PY'
import json, sys
s = json.loads(sys.argv[1])
# OOF3D's snaprefine_1 has 310 nodes and 1,160 tetrahedra: one round-off
# tie decided the other way leaves a later element only its deadlock
# alternatives (a centre node more; the unit test CHK3D-3 proves the tie).
assert s["nodes"] == 311 and s["tetrahedra"] == 1165 and s["illegal"] == 0, s
PY
then ok; else bad "snap-refine3d: $out $(cat "$work/err")"; fi
out=$("$tool" stats3d --volume "$data/oof3d/categories_5color_6070737caf.json" --skeleton "$work/r3.json" --csv "$work/r3.csv")
if [ $? -eq 0 ] && [ "$(wc -l < "$work/r3.csv")" -eq 1940 ]; then ok; else bad "stats3d: $out"; fi
# The node movers: with OOF3D's seed and single-precision positions,
# surface-smooth3d repeats OOF3D's surfacesmooth1 reference node for node.
ref3="$testdir/data/oof3d-reference/skeletons"
out=$("$tool" surface-smooth3d --volume "$data/oof3d/categories_bluegreen_3a387c3334.json" --skeleton "$ref3/modgroups_bg.json" \
      --alpha 1 --gamma 0.1 --iterations 20 --float-positions -o "$work/ss3.json" -o "$work/ss3.vtu" 2>"$work/err")
if [ $? -eq 0 ] && "$python" - "$work/ss3.json" "$ref3/surfacesmooth1.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))["nodes"]
b = json.load(open(sys.argv[2]))["nodes"]
assert len(a) == len(b) == 125 and a == b
PY
then ok; else bad "surface-smooth3d: $out $(cat "$work/err")"; fi
if "$python" "$testdir/check_mesh_files.py" "$work/ss3.vtu" 125 tetra=320; then ok; else bad "surface-smooth3d output"; fi
out=$("$tool" snap-nodes3d --volume "$data/oof3d/5color_stack.tif" --skeleton "$ref3/modbase.json" --alpha 1 \
      -o "$work/sn3.json" 2>"$work/err")
if [ $? -eq 0 ] && "$python" - "$work/sn3.json" "$ref3/snapnodes.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))["nodes"]
b = json.load(open(sys.argv[2]))["nodes"]
assert len(a) == len(b) == 125 and a == b
PY
then ok; else bad "snap-nodes3d: $out $(cat "$work/err")"; fi
# Anneal the grid, then smooth the annealed skeleton (a grid node is at its
# neighbours' mean already).
for step in "anneal3d --delta 0.5 --targets heterogeneous:0.95 g3 a3" "smooth3d --targets all --alpha 0.7 a3 m3"; do
  set -- $step
  mover="$1 $2 $3 $4 $5"; from=$6; to=$7
  # shellcheck disable=SC2086
  out=$("$tool" $mover --volume "$v3" --skeleton "$work/$from.json" --iterations 2 -o "$work/$to.json" 2>"$work/err")
  if [ $? -eq 0 ] && "$python" - "$out" "$work/$to.json" "$work/$from.json" <<'PY'
import json, sys
s = json.loads(sys.argv[1])
a = json.load(open(sys.argv[2])); b = json.load(open(sys.argv[3]))
assert s["nodes"] == 125 and s["tetrahedra"] == 320 and s["illegal"] == 0, s
assert a["elements"] == b["elements"] and a["nodes"] != b["nodes"]
# Nodes on the box's faces stay on them.
for p, q in zip(a["nodes"], b["nodes"]):
    for k in range(3):
        if q[k] in (0.0, 20.0):
            assert p[k] == q[k], (p, q)
PY
  then ok; else bad "$mover: $out $(cat "$work/err")"; fi
done
# auto3d: the automatic 3D skeleton; every output, the cut planes as a PNG.
out=$("$tool" auto3d "$v3" --progress yes -o "$work/a3d.json" -o "$work/a3d.vtu" -o "$work/a3d.msh" \
      -o "$work/a3d.inp" -o "$work/a3d.png" 2>"$work/err")
if [ $? -eq 0 ] && [ "$(grep -c '^phasemesh: ' "$work/err")" -eq 8 ] && "$python" - "$out" "$work/a3d.png" <<'PY'
import json, struct, sys
s = json.loads(sys.argv[1])
assert s["illegal"] == 0 and s["homogeneity_index"] >= 0.95 and s["tetrahedra"] > 320, s
png = open(sys.argv[2], "rb").read()
assert png[:8] == b"\x89PNG\r\n\x1a\n"
width, height = struct.unpack(">II", png[16:24])
assert (width, height) == (3 * 320 + 20, 320), (width, height)
PY
then ok; else bad "auto3d: $out $(cat "$work/err")"; fi
n3=$("$python" -c 'import json,sys; s=json.load(open(sys.argv[1])); print(len(s["nodes"]), len(s["elements"]))' "$work/a3d.json")
set -- $n3
if "$python" "$testdir/check_mesh_files.py" "$work/a3d.vtu" "$1" tetra="$2" && \
   "$python" "$testdir/check_mesh_files.py" "$work/a3d.inp" "$1" tetra="$2"; then ok; else bad "auto3d output"; fi
# The same skeleton again with the same seed; fractional units give the same grid.
out2=$("$tool" auto3d "$v3" --maxscale 0.2 --minscale 0.05 --units fractional -o "$work/a3e.json")
if [ $? -eq 0 ] && cmp -s "$work/a3d.json" "$work/a3e.json"; then ok; else bad "auto3d fractional: $out2"; fi
# mesh3d: the volume mesh at its defaults (homogeneity 0.98, dihedral angles >= 10 degrees).
out=$("$tool" mesh3d "$v3" -o "$work/m3d.json" -o "$work/m3d.vtu" -o "$work/m3d.msh" -o "$work/m3d.inp" \
      -o "$work/m3d.png" 2>"$work/err")
if [ $? -eq 0 ] && [ ! -s "$work/err" ] && "$python" - "$out" <<'PY'
import json, sys
s = json.loads(sys.argv[1])
assert s["tetrahedra"] == 12894 and s["illegal"] == 0, s
assert s["homogeneity_index"] >= 0.98 and s["min_dihedral_deg"] >= 10, s
PY
then ok; else bad "mesh3d: $out $(cat "$work/err")"; fi
if "$python" "$testdir/check_mesh_files.py" "$work/m3d.vtu" 2611 tetra=12894 && \
   "$python" "$testdir/check_mesh_files.py" "$work/m3d.inp" 2611 tetra=12894 && \
   "$python" "$testdir/check_mesh_files.py" "$work/m3d.msh" 2611 tetra=12894 triangle=1100; then ok; else bad "mesh3d output"; fi
out=$("$tool" mesh3d "$v3" --no-moves -o "$work/m3n.json")
if [ $? -eq 0 ] && "$python" - "$out" <<'PY'
import json, sys
s = json.loads(sys.argv[1])
assert s["tetrahedra"] == 14738 and s["homogeneity_index"] >= 0.98, s
assert s["min_dihedral_deg"] >= 45 - 1e-9 and s["max_dihedral_deg"] <= 120 + 1e-9, s
PY
then ok; else bad "mesh3d --no-moves: $out"; fi
# rationalize3d on the bad skeleton of OOF3D's rationalize test.
out=$("$tool" rationalize3d --volume "$data/oof3d/categories_5color_6070737caf.json" --skeleton "$ref3/bad.skel.json" \
      --alpha 0.3 --float-positions -o "$work/rat3.json" 2>"$work/err")
if [ $? -eq 0 ] && "$python" - "$out" <<'PY'
import json, sys
s = json.loads(sys.argv[1])
assert s["nodes"] == 444 and s["tetrahedra"] == 1852 and s["illegal"] == 0, s
PY
then ok; else bad "rationalize3d: $out $(cat "$work/err")"; fi
for args in "grid3d $v3 --nx 0 --ny 4 --nz 4 -o $work/bad3.json" \
            "grid3d $v3 --nx 4 --ny 4 --nz 4 --arrangement liberal -o $work/bad3.json" \
            "grid3d $data/small.ppm $data/two_circles.png --nx 2 --ny 2 --nz 2 -o $work/bad3.json" \
            "refine3d --volume $v3 --skeleton $work/g3.json --targets bogus -o $work/bad3.json" \
            "refine3d --volume $v3 --skeleton $work/g3.json --targets element-group:none -o $work/bad3.json" \
            "refine3d --volume $v3 --skeleton $work/g3.json --criterion min-volume:x:voxel -o $work/bad3.json" \
            "refine3d --volume $data/small.ppm --skeleton $work/g3.json -o $work/bad3.json" \
            "refine3d --volume $v3 --skeleton $work/g3.vtu -o $work/bad3.json" \
            "refine3d --volume $v3 --skeleton $work/g3.json -o $work/g3.json" \
            "snap-refine3d --volume $v3 --skeleton $work/g3.json --min-distance -1 -o $work/bad3.json" \
            "anneal3d --volume $v3 --skeleton $work/g3.json --delta 0 -o $work/bad3.json" \
            "anneal3d --volume $v3 --skeleton $work/g3.json --targets node-group:none -o $work/bad3.json" \
            "smooth3d --volume $v3 --skeleton $work/g3.json --targets bogus -o $work/bad3.json" \
            "smooth3d --volume $v3 --skeleton $work/g3.json --alpha 2 -o $work/bad3.json" \
            "surface-smooth3d --volume $v3 --skeleton $work/g3.json --gamma 1.5 -o $work/bad3.json" \
            "snap-nodes3d --volume $v3 --skeleton $work/g3.json --targets node-group:x -o $work/bad3.json" \
            "auto3d $v3 --units pixel -o $work/bad3.json" \
            "auto3d $v3 --minscale 0.01 -o $work/bad3.json" \
            "auto3d $v3 --maxscale 2 --minscale 3 -o $work/bad3.json" \
            "auto3d $v3 --threshold 1.5 -o $work/bad3.json" \
            "auto3d $v3 --arrangement liberal -o $work/bad3.json" \
            "auto3d $v3 -o $work/bad3.json -o $work/bad3.png -o $v3" \
            "rationalize3d --volume $v3 --skeleton $work/g3.json --acute 50 -o $work/bad3.json" \
            "mesh3d $v3 --homogeneity 1.5 -o $work/bad3.json" \
            "mesh3d $v3 --min-dihedral 50 -o $work/bad3.json" \
            "mesh3d $v3 --max-size 0 -o $work/bad3.json" \
            "mesh3d $v3 --units pixel -o $work/bad3.json"; do
  # shellcheck disable=SC2086
  "$tool" $args >/dev/null 2>"$work/err"
  st=$?
  if [ $st -ne 0 ] && [ "$(wc -l < "$work/err")" -eq 1 ] && [ ! -e "$work/bad3.json" ]; then ok; else bad "3D refusal ($st): $args: $(cat "$work/err")"; fi
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
