// benchmark/compare_mesh2.cpp -- phasemesh's Auto against CGAL Mesh_2 on
// label images: one CSV row per (image, method, parameters) with the mesh's
// statistics and the median time of the runs (scripts/benchmark makes the
// tables and plots from it).
//
//   compare_mesh2 [--quick] [--repeats N] IMAGE...
//
// For an image W pixels wide, maxscale = 60 W / 484 pixels (the paper's 60 on
// its 484-pixel images) for both: phasemesh's maxscale and Mesh_2's size
// bound. phasemesh (Epick) sweeps minscale (20, 10, 5, 2.5 times W / 484;
// --quick: 20, 10, 5) and the threshold (0.9, 0.95, 0.98; --quick: 0.9,
// 0.97); phasemesh with Epeck runs the paper's parameters. Mesh_2 runs with
// exact pixel boundaries and with boundaries simplified at 0.5, 1, 2 and 3
// pixels (--quick: 1 and 2). `seconds` is the median of N runs (default 5;
// Epeck in --quick mode: 1) of the meshing alone, the image already read.
#include "mesh2_baseline.h"

#include <phasemesh/auto_skeleton.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/skeleton_statistics.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

template <class Mesh>
double median_seconds(int repeats, const std::function<Mesh()>& make, Mesh& result) {
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    Mesh mesh = make();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (r == 0) result = std::move(mesh);
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

template <class Mesh>
void row(const std::string& image, const std::string& method, const std::string& parameters, const Mesh& mesh,
         const phasemesh::Category_runs& runs, double seconds) {
  const phasemesh::Skeleton_statistics s = phasemesh::skeleton_statistics(mesh, runs);
  std::printf("%s,%s,%s,%zu,%zu,%.6f,%zu,%.3f,%.3f,%.5f,%.5f,%.6f\n", image.c_str(), method.c_str(),
              parameters.c_str(), s.elements, s.triangles + 2 * s.quads, s.homogeneity_index, s.below_0_9,
              s.min_angle_deg, s.max_angle_deg, s.mean_shape_energy, s.max_shape_energy, seconds);
  std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int repeats = 5;
  std::vector<std::string> images;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--repeats" && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else images.push_back(a);
  }
  if (images.empty()) {
    std::cerr << "usage: compare_mesh2 [--quick] [--repeats N] IMAGE...\n";
    return 2;
  }
  std::printf("image,method,parameters,elements,triangles_equivalent,homogeneity_index,below_0.9,min_angle_deg,"
              "max_angle_deg,mean_shape_energy,max_shape_energy,seconds\n");
  namespace params = phasemesh::parameters;
  for (const std::string& path : images) {
    try {
      const phasemesh::Label_image image = phasemesh::read_label_image(path);
      const std::string name = std::filesystem::path(path).filename().string();
      const phasemesh::Category_runs runs(image);
      const double unit = double(image.width()) / 484.0, maxscale = 60 * unit;
      const std::vector<double> minscales = quick ? std::vector<double>{20, 10, 5} : std::vector<double>{20, 10, 5, 2.5};
      const std::vector<double> thresholds = quick ? std::vector<double>{0.9, 0.97} : std::vector<double>{0.9, 0.95, 0.98};
      char p[160];
      for (double m : minscales)
        for (double t : thresholds) {
          using Mesh = phasemesh::Skeleton<Epick>;
          Mesh mesh;
          const double seconds = median_seconds<Mesh>(repeats, [&] {
            Mesh out;
            phasemesh::auto_skeleton(out, runs, params::maxscale(maxscale).minscale(m * unit).threshold(t));
            return out;
          }, mesh);
          std::snprintf(p, sizeof(p), "maxscale %.4g minscale %.4g threshold %.2f", maxscale, m * unit, t);
          row(name, "phasemesh_epick", p, mesh, runs, seconds);
        }
      {
        using Mesh = phasemesh::Skeleton<Epeck>;
        Mesh mesh;
        const double seconds = median_seconds<Mesh>(quick ? 1 : repeats, [&] {
          Mesh out;
          phasemesh::auto_skeleton(out, runs, params::maxscale(maxscale).minscale(20 * unit).threshold(0.9));
          return out;
        }, mesh);
        std::snprintf(p, sizeof(p), "maxscale %.4g minscale %.4g threshold 0.90", maxscale, 20 * unit);
        row(name, "phasemesh_epeck", p, mesh, runs, seconds);
      }
      const std::vector<double> tolerances = quick ? std::vector<double>{0, 1, 2} : std::vector<double>{0, 0.5, 1, 2, 3};
      for (double tol : tolerances) {
        using Mesh = phasemesh::Skeleton<Epick>;
        phasemesh_benchmark::Mesh2_options options;
        options.size = maxscale;
        options.simplify_tolerance = tol;
        Mesh mesh;
        const double seconds = median_seconds<Mesh>(repeats, [&] {
          return phasemesh_benchmark::mesh2_baseline<Mesh>(image, options);
        }, mesh);
        std::snprintf(p, sizeof(p), "size %.4g shape 0.125%s", maxscale,
                      tol > 0 ? (" tolerance " + std::to_string(tol).substr(0, 3) + " px").c_str() : "");
        row(name, tol > 0 ? "mesh_2_simplified_" + std::to_string(tol).substr(0, 3) + "px" : "mesh_2_exact", p, mesh,
            runs, seconds);
      }
    } catch (const std::exception& e) {
      std::cerr << "compare_mesh2: " << path << ": " << e.what() << '\n';
      return 1;
    }
  }
  return 0;
}
