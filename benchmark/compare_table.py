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
           "min_angle_deg", "max_angle_deg", "mean_shape_energy", "max_shape_energy", "seconds"]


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
