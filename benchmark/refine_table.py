#!/usr/bin/env python3
"""refine_table.py RESULT.json -- the markdown table of bench_refine."""
import json
import sys


def main():
    print("| divider, rules | grid | elements created | ms per refine | elements created per second |")
    print("|---|---:|---:|---:|---:|")
    for r in json.load(open(sys.argv[1]))["benchmarks"]:
        name, n = r["name"].split("/")[:2]
        label = name.replace("BM_refine_", "").replace("_quick", ", quick").replace("_large", ", large").replace("_", " ")
        print("| %s | %sx%s | %d | %.2f | %.0f |" % (label, n, n, r["elements_created"], r["real_time"],
                                                  r["elements_created_per_second"]))


if __name__ == "__main__":
    main()
