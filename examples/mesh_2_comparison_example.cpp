// examples/mesh_2_comparison_example.cpp -- phasemesh's mesh beside CGAL
// Mesh_2's on the same image and the same size bound, measured by the same
// statistics (phasemesh/mesh_2_baseline.h makes Mesh_2's triangulation a
// phasemesh skeleton).
//
//   mesh_2_comparison_example [IMAGE [MAX_SIZE]]
//
// With no arguments: the bundled two_circles.png, max_size 12 pixels; Mesh_2
// with exact (merged-run) pixel boundaries and simplified at 1 pixel, and
// phasemesh's mesh at the homogeneity index of each Mesh_2 mesh.
#include <phasemesh/io/read_image.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/mesh_2_baseline.h>
#include <phasemesh/mesh_image.h>
#include <phasemesh/skeleton_statistics.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

using Mesh = phasemesh::Skeleton<CGAL::Exact_predicates_inexact_constructions_kernel>;

static void print(const char* name, const Mesh& mesh, const phasemesh::Category_runs& runs) {
  const phasemesh::Skeleton_statistics s = phasemesh::skeleton_statistics(mesh, runs);
  std::printf("%-26s %7zu %7zu %9.5f %9.2f %9.2f %9zu\n", name, s.elements, s.triangles + 2 * s.quads,
              s.homogeneity_index, s.min_angle_deg, s.max_angle_deg, s.below_0_9);
}

int main(int argc, char** argv) {
  namespace params = phasemesh::parameters;
  const std::string image_path = argc > 1 ? argv[1] : PHASEMESH_DATA_DIR "/two_circles.png";
  const double max_size = argc > 2 ? std::atof(argv[2]) : 12.0;
  try {
    const phasemesh::Category_runs runs(phasemesh::read_label_image(image_path));
    std::printf("%-26s %7s %7s %9s %9s %9s %9s\n", "mesh", "elems", "tri-eq", "index", "min angle", "max angle",
                "below 0.9");
    for (const double tolerance : {0.0, 1.0}) {
      Mesh mesh_2, ours;
      phasemesh::mesh_2_baseline(mesh_2, runs, params::max_size(max_size).simplification_tolerance(tolerance));
      const double index = phasemesh::skeleton_statistics(mesh_2, runs).homogeneity_index;
      phasemesh::mesh_image(ours, runs, params::homogeneity(std::min(1.0, index)).max_size(max_size));
      if (!phasemesh::is_valid_skeleton(mesh_2, runs.domain()) || !phasemesh::is_valid_skeleton(ours, runs.domain())) {
        std::cerr << "mesh_2_comparison_example: a mesh is not valid\n";
        return 1;
      }
      print(tolerance > 0 ? "Mesh_2, simplified at 1 px" : "Mesh_2, exact boundaries", mesh_2, runs);
      print("phasemesh mesh, same index", ours, runs);
    }
  } catch (const std::exception& e) {
    std::cerr << "mesh_2_comparison_example: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
