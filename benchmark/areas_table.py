#!/usr/bin/env python3
"""areas_table.py RESULT.json -- the markdown table of bench_category_areas:
time per element of phasemesh and brute force, their ratio, and phasemesh's
time per element divided by the element's width (flat if the cost grows with
the perimeter, not the area)."""
import json
import sys


def main():
    runs = json.load(open(sys.argv[1]))["benchmarks"]
    times = {}
    for r in runs:
        name, width = r["name"].split("/")[:2]
        times[(name, int(width))] = r["seconds_per_element"] * 1e6  # microseconds
    widths = sorted({w for _, w in times})
    print("| element width (px) | phasemesh (µs/element) | brute force (µs/element) | speed-up | phasemesh µs per px of width |")
    print("|---:|---:|---:|---:|---:|")
    for w in widths:
        ours, brute = times[("BM_phasemesh", w)], times[("BM_brute_force", w)]
        print("| %d | %.2f | %.1f | %.1fx | %.3f |" % (w, ours, brute, brute / ours, ours / w))


if __name__ == "__main__":
    main()
