#!/usr/bin/env python3
"""check_mesh_files.py FILE NODES [CELLTYPE=COUNT ...]

Reads a mesh file with meshio (an independent reader) and checks its number of
points and of cells of each type, e.g. `check_mesh_files.py m.vtu 81 quad=64`
(line cells, the boundaries of a .msh file, are counted only if named).
"""
import sys

import meshio


def main():
    path, nodes = sys.argv[1], int(sys.argv[2])
    expected = dict((k, int(v)) for k, v in (a.split("=") for a in sys.argv[3:]))
    mesh = meshio.read(path)
    counts = {}
    for block in mesh.cells:
        if block.type == "line" and "line" not in expected:
            continue  # a .msh file's boundary lines, unless asked for
        counts[block.type] = counts.get(block.type, 0) + len(block.data)
    problems = []
    if len(mesh.points) != nodes:
        problems.append("%d points, expected %d" % (len(mesh.points), nodes))
    if counts != expected:
        problems.append("cells %s, expected %s" % (counts, expected))
    if problems:
        print("%s: %s" % (path, "; ".join(problems)))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
