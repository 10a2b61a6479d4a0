#!/usr/bin/env python3
"""compare_table.py RESULTS.csv [--plots DIR]

Markdown tables from compare_mesh2's CSV: every row per image, then the
comparison at matched homogeneity (for each Mesh_2 run with simplified
boundaries, the phasemesh Epick run with the fewest triangles-equivalent among
those whose homogeneity index is within 0.002 of Mesh_2's, or above it), the
Epeck / Epick time ratio, and with --plots one homogeneity-versus-elements
picture per image (matplotlib).
"""
import csv
import os
import sys
from collections import OrderedDict

COLUMNS = ["method", "parameters", "elements", "triangles_equivalent", "homogeneity_index", "below_0.9",
           "min_angle_deg", "max_angle_deg", "mean_shape_energy", "max_shape_energy", "seconds", "share_below_10",
           "share_below_20", "share_above_150"]
# the Mesh_2 rows the acceptance of issue 10 judges against
JUDGED = ("mesh_2_exact", "mesh_2_simplified_1.0px", "mesh_2_simplified_2.0px")
TIGHT = ("ellipses5.png", "ellipses484.png", "small484.ppm")


def fewest(rows, level):
    """The row with the fewest triangles-equivalent among those at or above the level (within the index's
    round-off), or None."""
    ok = [r for r in rows if float(r["homogeneity_index"]) >= level - 1e-9]
    return min(ok, key=lambda r: int(r["triangles_equivalent"])) if ok else None


def dominance(by_image):
    print("### Dominance: the fewest triangles-equivalent each method needs for each Mesh_2 row's homogeneity\n")
    print("Same size bound for all (Mesh_2's size = mesh's max_size = Auto's maxscale = 60 W/484). For each "
          "Mesh_2 row, the run of each method with the fewest triangles-equivalent among those whose index is at "
          "least that row's; its smallest angle, its shares of corner angles below 10 and 20 degrees and above "
          "150 degrees, and its number of elements below homogeneity 0.9. Ratio: mesh / Mesh_2, mesh / Auto.\n")
    print("| image | Mesh_2 row | level | Mesh_2 tri-eq | min angle | <10 | <20 | >150 | below 0.9 "
          "| mesh tri-eq | min angle | <10 | <20 | >150 | below 0.9 "
          "| Auto tri-eq | min angle | below 0.9 | mesh / Mesh_2 | mesh / Auto |")
    print("|" + "---|" * 20)
    verdicts = []
    for image, rs in by_image.items():
        ours = [r for r in rs if r["method"] in ("phasemesh_mesh", "phasemesh_mesh_at_auto")]
        auto = [r for r in rs if r["method"] == "phasemesh_epick"]
        for m in (r for r in rs if r["method"].startswith("mesh_2")):
            h = float(m["homogeneity_index"])
            o, a = fewest(ours, h), fewest(auto, h)
            def cells(r, full=True):
                if r is None:
                    return ["none"] + [""] * (5 if full else 2)
                c = [r["triangles_equivalent"], "%.1f" % float(r["min_angle_deg"])]
                if full:
                    c += ["%.3f" % float(r["share_below_10"]), "%.3f" % float(r["share_below_20"]),
                          "%.3f" % float(r["share_above_150"])]
                return c + [r["below_0.9"]]
            ratio = int(o["triangles_equivalent"]) / int(m["triangles_equivalent"]) if o else float("nan")
            ratio_auto = int(o["triangles_equivalent"]) / int(a["triangles_equivalent"]) if o and a else float("nan")
            print("| " + " | ".join([image, m["method"], "%.4f" % h] + cells(m) + cells(o) + cells(a, False) +
                                    ["%.2f" % ratio, "%.2f" % ratio_auto]) + " |")
            if m["method"] in JUDGED:
                bound = 0.5 if image.replace("-denoised", "") in TIGHT and "denoised" not in image else 0.7
                verdicts.append((image, m["method"], ratio, bound))
    print()
    failed = [v for v in verdicts if not (v[2] <= v[3])]
    print("Against Mesh_2 (exact with merged runs, 1 and 2 px; at most 0.7x, 0.5x on ellipses5, ellipses484 and "
          "small484): %d of %d rows met%s\n" % (len(verdicts) - len(failed), len(verdicts),
          "; missed: " + ", ".join("%s %s %.2f (bound %.1f)" % v for v in failed) if failed else ""))
    print("| image | Auto paper run tri-eq | index | mesh tri-eq at that index | ratio |")
    print("|---|---|---|---|---|")
    for image, rs in by_image.items():
        paper = [r for r in rs if r["method"] == "phasemesh_epick" and "threshold 0.90" in r["parameters"]]
        ours = [r for r in rs if r["method"] in ("phasemesh_mesh", "phasemesh_mesh_at_auto")]
        if not paper:
            continue
        a = min(paper, key=lambda r: float(r["parameters"].split("minscale ")[1].split()[0]) * -1)
        o = fewest(ours, float(a["homogeneity_index"]))
        print("| %s | %s | %.4f | %s | %s |" % (image, a["triangles_equivalent"], float(a["homogeneity_index"]),
              o["triangles_equivalent"] if o else "none",
              "%.2f" % (int(o["triangles_equivalent"]) / int(a["triangles_equivalent"])) if o else ""))
    print()
    print("| image | mesh at Auto's index: seconds | index | Mesh_2 run at or above that index | seconds | mesh / Mesh_2 |")
    print("|---|---|---|---|---|---|")
    for image, rs in by_image.items():
        at = [r for r in rs if r["method"] == "phasemesh_mesh_at_auto"]
        if not at:
            continue
        o = at[0]
        m2 = [r for r in rs if r["method"].startswith("mesh_2") and
              float(r["homogeneity_index"]) >= float(o["homogeneity_index"]) - 1e-9]
        m = min(m2, key=lambda r: float(r["seconds"])) if m2 else None
        print("| %s | %.4f | %.4f | %s | %s | %s |" % (image, float(o["seconds"]), float(o["homogeneity_index"]),
              m["method"] if m else "none", "%.4f" % float(m["seconds"]) if m else "",
              "%.2f" % (float(o["seconds"]) / float(m["seconds"])) if m else ""))
    print()


def main():
    path = sys.argv[1]
    plots = sys.argv[sys.argv.index("--plots") + 1] if "--plots" in sys.argv else None
    rows = list(csv.DictReader(open(path)))
    by_image = OrderedDict()
    for r in rows:
        by_image.setdefault(r["image"], []).append(r)
    for image, rs in by_image.items():
        print("### %s\n" % image)
        print("| " + " | ".join(COLUMNS) + " |")
        print("|" + "---|" * len(COLUMNS))
        for r in rs:
            print("| " + " | ".join(r[c] for c in COLUMNS) + " |")
        print()
    print("### At matched homogeneity (within 0.002, or better)\n")
    print("| image | Mesh_2 run | Mesh_2 triangles | Mesh_2 index | phasemesh run | phasemesh triangles-eq. | "
          "phasemesh index | ratio |")
    print("|---|---|---|---|---|---|---|---|")
    for image, rs in by_image.items():
        ours = [r for r in rs if r["method"] == "phasemesh_epick"]
        for m in (r for r in rs if "simplified" in r["method"]):
            h = float(m["homogeneity_index"])
            ok = [r for r in ours if float(r["homogeneity_index"]) >= h - 0.002]
            if not ok:
                print("| %s | %s | %s | %.4f | none within 0.002 | | | |" % (image, m["method"], m["triangles_equivalent"], h))
                continue
            best = min(ok, key=lambda r: int(r["triangles_equivalent"]))
            ratio = int(best["triangles_equivalent"]) / int(m["triangles_equivalent"])
            print("| %s | %s | %s | %.4f | %s | %s | %.4f | %.2f |" % (
                image, m["method"], m["triangles_equivalent"], h, best["parameters"], best["triangles_equivalent"],
                float(best["homogeneity_index"]), ratio))
    print()
    dominance(by_image)
    print("### Speed: the paper's parameters (maxscale 60 W/484, minscale 20 W/484, threshold 0.9)\n")
    print("| image | elements | Epick seconds | Epeck seconds | Epeck / Epick | seconds per 1000 elements (Epick) |")
    print("|---|---|---|---|---|---|")
    for image, rs in by_image.items():
        pick = [r for r in rs if r["method"] == "phasemesh_epick" and "threshold 0.90" in r["parameters"]]
        peck = [r for r in rs if r["method"] == "phasemesh_epeck"]
        if not pick or not peck:
            continue
        a, b = pick[0], peck[0]
        ta, tb = float(a["seconds"]), float(b["seconds"])
        print("| %s | %s | %.4f | %.3f | %.0f | %.4f |" % (image, a["elements"], ta, tb, tb / ta,
                                                             1000 * ta / int(a["elements"])))
    print()
    if plots:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        os.makedirs(plots, exist_ok=True)
        for image, rs in by_image.items():
            fig, ax = plt.subplots(figsize=(5, 3.6))
            for label, keep, marker in (("phasemesh auto", lambda r: r["method"] == "phasemesh_epick", "o"),
                                        ("phasemesh mesh", lambda r: r["method"].startswith("phasemesh_mesh")
                                         and "unbounded" not in r["method"], "^"),
                                        ("Mesh_2", lambda r: r["method"].startswith("mesh_2"), "s")):
                pts = sorted((int(r["triangles_equivalent"]), float(r["homogeneity_index"])) for r in rs if keep(r))
                if pts:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, linestyle="", label=label)
            ax.set_xscale("log")
            ax.set_xlabel("triangles-equivalent (a quad counts two)")
            ax.set_ylabel("homogeneity index")
            ax.set_title(image)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend()
            fig.tight_layout()
            fig.savefig(os.path.join(plots, "bench-%s.png" % os.path.splitext(image)[0]), dpi=80)
            plt.close(fig)


if __name__ == "__main__":
    main()
