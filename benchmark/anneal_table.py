#!/usr/bin/env python3
"""anneal_table.py RESULT.json -- the markdown table of bench_anneal."""
import json
import sys


def main():
    print("| kernel | alpha | ms per iteration (10,201 nodes) | moves per second | accepted |")
    print("|---|---:|---:|---:|---:|")
    for r in json.load(open(sys.argv[1]))["benchmarks"]:
        name, arg = r["name"].split("/")[:2]
        print("| %s | %.1f | %.1f | %.0f | %.0f %% |" % (name.replace("BM_anneal_", "").capitalize(), int(arg) / 10.0,
                                                   r["real_time"], r["moves_per_second"], 100 * r["accepted_fraction"]))


if __name__ == "__main__":
    main()
