#!/usr/bin/env python3
"""compare_mesh3_table.py ROWS.jsonl -- the tables of compare_mesh3's runs:
every run per volume; mesh3d against each Mesh_3 run, at that run's
homogeneity index over its tetrahedra (mesh3d's covers the box); then auto3d against the coarsest Mesh_3 run at equal or
higher homogeneity (or the most homogeneous, when none reaches it), once by
the index over the tetrahedra and once by the index over the box (what no
tetrahedron covers counts as missed)."""
import json
import os
import sys


def main():
    rows = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")]
    volumes = []
    for r in rows:
        if r["volume"] not in volumes:
            volumes.append(r["volume"])
    print("| volume | method | parameters | tetrahedra | homogeneity index (tetrahedra / box) "
          "| smallest / largest dihedral (deg) | box covered | seconds | peak MiB |")
    print("|---|---|---|---|---|---|---|---|---|")
    for v in volumes:
        for r in (r for r in rows if r["volume"] == v):
            print("| %s | %s | %s | %d | %.4f / %.4f | %.2f / %.2f | %.4f | %.3f | %.1f |" % (
                os.path.basename(v), r["method"], " ".join(r["parameters"]) or "defaults", r["tetrahedra"],
                r["homogeneity_index"], r["box_homogeneity"], r["min_dihedral_deg"], r["max_dihedral_deg"], r["covered_volume"],
                r["seconds"], r["peak_mib"]))
    mesh3d_against_mesh3(rows, volumes)
    for key, what in (("homogeneity_index", "the index over the tetrahedra"),
                      ("box_homogeneity", "the index over the box")):
        print()
        print("auto3d against Mesh_3 at equal or higher homogeneity, by %s (ratios auto3d / Mesh_3):" % what)
        print()
        print("| volume | auto3d: tetrahedra, index, smallest dihedral | Mesh_3: parameters, tetrahedra, index, "
              "smallest dihedral | tetrahedra ratio | time ratio |")
        print("|---|---|---|---|---|")
        for v in volumes:
            ours = [r for r in rows if r["volume"] == v and r["method"] == "auto3d"]
            theirs = [r for r in rows if r["volume"] == v and r["method"] == "mesh3"]
            if not ours or not theirs:
                continue
            a = ours[0]
            reaching = [r for r in theirs if r[key] >= a[key]]
            if reaching:
                m = min(reaching, key=lambda r: r["tetrahedra"])
                note = ""
            else:
                m = max(theirs, key=lambda r: r[key])
                note = " (none reaches auto3d's; the most homogeneous)"
            print("| %s | %d, %.4f, %.2f | %s, %d, %.4f, %.2f%s | %.2f | %.2f |" % (
                os.path.basename(v), a["tetrahedra"], a[key], a["min_dihedral_deg"], " ".join(m["parameters"]),
                m["tetrahedra"], m[key], m["min_dihedral_deg"], note, a["tetrahedra"] / m["tetrahedra"],
                a["seconds"] / m["seconds"]))

def mesh3d_against_mesh3(rows, volumes):
    print()
    print("mesh3d at each Mesh_3 run's homogeneity index (over its tetrahedra; ratios mesh3d / Mesh_3):")
    print()
    print("| volume | Mesh_3: parameters, tetrahedra, index (tetrahedra / box), smallest dihedral, seconds "
          "| mesh3d: tetrahedra, index, smallest dihedral, seconds | tetrahedra ratio | time ratio |")
    print("|---|---|---|---|---|")
    for v in volumes:
        ours = {float(r["parameters"][0]): r for r in rows if r["volume"] == v and r["method"] == "mesh3d"}
        for m in (r for r in rows if r["volume"] == v and r["method"] == "mesh3"):
            a = ours.get(m["homogeneity_index"])
            if a is None:
                continue
            print("| %s | %s, %d, %.4f / %.4f, %.2f, %.3f | %d, %.4f, %.2f, %.3f | %.2f | %.2f |" % (
                os.path.basename(v), " ".join(m["parameters"]), m["tetrahedra"], m["homogeneity_index"],
                m["box_homogeneity"], m["min_dihedral_deg"], m["seconds"], a["tetrahedra"], a["homogeneity_index"],
                a["min_dihedral_deg"], a["seconds"], a["tetrahedra"] / m["tetrahedra"], a["seconds"] / m["seconds"]))


if __name__ == "__main__":
    main()
