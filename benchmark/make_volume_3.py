#!/usr/bin/env python3
"""Writes the synthetic label volumes of the 3D benchmark as a raw uint8 volume
with its JSON header (the format phasemesh's raw volume reader takes:
index = ix + nx*(iy + ny*iz)).

  make_volume_3.py inclusions N OUT.json   N^3 voxels: a matrix (0) with three
      spheres (1), two tilted ellipsoids (2) and a tilted thin plate (3), all
      sized in fractions of N, so every N gives the same geometry
  make_volume_3.py films N OUT.json        N^3 voxels, three phases: a matrix
      (0), two thin tilted films 2 voxels thick (1) and specks of 1-3 voxels
      (2) scattered by a fixed seed

Pure Python (no numpy): the 128^3 inclusions volume takes about 20 s.
"""
import json
import math
import os
import random
import sys


def inclusions(n):
    v = bytearray(n * n * n)

    def fill(category, centre, inside, reach):
        """Voxels whose centre is inside, searched within `reach` of the centre."""
        cx, cy, cz = (c * n for c in centre)
        r = reach * n
        for k in range(max(0, int(cz - r)), min(n, int(cz + r) + 2)):
            z = (k + 0.5 - cz) / n
            for j in range(max(0, int(cy - r)), min(n, int(cy + r) + 2)):
                y = (j + 0.5 - cy) / n
                row = n * (j + n * k)
                for i in range(max(0, int(cx - r)), min(n, int(cx + r) + 2)):
                    if inside((i + 0.5 - cx) / n, y, z):
                        v[row + i] = category

    def sphere(radius):
        return lambda x, y, z: x * x + y * y + z * z <= radius * radius

    def ellipsoid(a, b, c, angle):
        ca, sa = math.cos(angle), math.sin(angle)

        def inside(x, y, z):
            u, w = ca * x + sa * y, -sa * x + ca * y  # rotated about z
            return (u / a) ** 2 + (w / b) ** 2 + (z / c) ** 2 <= 1
        return inside

    fill(1, (0.30, 0.32, 0.50), sphere(0.16), 0.17)
    fill(1, (0.50, 0.72, 0.26), sphere(0.11), 0.12)
    fill(1, (0.25, 0.75, 0.75), sphere(0.07), 0.08)
    fill(2, (0.70, 0.50, 0.68), ellipsoid(0.24, 0.10, 0.07, 0.6), 0.25)
    fill(2, (0.45, 0.55, 0.55), ellipsoid(0.14, 0.06, 0.05, -0.9), 0.15)
    # A thin plate: |distance to a tilted plane| < 1.5 voxels, within a disc.
    normal = (0.2, -0.35, 0.915)
    length = math.sqrt(sum(c * c for c in normal))
    normal = tuple(c / length for c in normal)
    half = 1.5 / n

    def plate(x, y, z):
        d = normal[0] * x + normal[1] * y + normal[2] * z
        return abs(d) <= half and x * x + y * y + z * z - d * d <= 0.22 ** 2
    fill(3, (0.55, 0.45, 0.86), plate, 0.23)
    return v, ["matrix", "spheres", "ellipsoids", "plate"]


def films(n):
    v = bytearray(n * n * n)
    # Two films 2 voxels thick: |n . p - d| <= 1 voxel, n a unit normal.
    for (a, b, c, d) in ((0.1, 0.2, 1.0, 0.35), (0.3, -0.1, 1.0, 0.75)):
        length = math.sqrt(a * a + b * b + c * c)
        a, b, c = a / length, b / length, c / length
        for k in range(n):
            for j in range(n):
                row = n * (j + n * k)
                s = b * (j + 0.5) + c * (k + 0.5) - d * n
                for i in range(n):
                    if abs(a * (i + 0.5) + s) <= 1.0:
                        v[row + i] = 1
    rng = random.Random(20261222)
    for _ in range(max(1, n * n * n // 2000)):
        size = rng.randint(1, 3)
        i, j, k = (rng.randrange(0, n - size + 1) for _ in range(3))
        for dk in range(size):
            for dj in range(size):
                for di in range(size):
                    v[i + di + n * (j + dj + n * (k + dk))] = 2
    return v, ["matrix", "films", "specks"]


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("inclusions", "films"):
        sys.exit("usage: make_volume_3.py inclusions|films N OUT.json")
    n = int(sys.argv[2])
    if n < 4:
        sys.exit("N must be at least 4")
    out = sys.argv[3]
    if not out.endswith(".json"):
        sys.exit("OUT must end in .json (the raw file is written beside it)")
    voxels, names = (inclusions if sys.argv[1] == "inclusions" else films)(n)
    raw = out[:-5] + ".raw"
    counts = [voxels.count(bytes([c])) for c in range(len(names))]
    header = {
        "file": os.path.basename(raw),
        "dtype": "uint8",
        "isize": [n, n, n],
        "size": [float(n)] * 3,
        "order": "index = ix + nx*(iy + ny*iz)",
        "groups_of_category": {str(c): [name] for c, name in enumerate(names)},
        "voxels_per_category": {str(c): counts[c] for c in range(len(names))},
        "made_by": "benchmark/make_volume_3.py " + " ".join(sys.argv[1:3]),
    }
    with open(raw, "wb") as f:
        f.write(voxels)
    with open(out, "w") as f:
        json.dump(header, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
