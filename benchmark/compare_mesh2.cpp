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

#include <phasemesh/auto_skeleton.h>
#include <phasemesh/io/png_picture.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/mesh_2_baseline.h>
#include <phasemesh/mesh_image.h>
#include <phasemesh/skeleton_statistics.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <queue>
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

/// The shares of the element corners with an angle below 10 and 20 degrees
/// and above 150 degrees.
template <class Mesh>
std::array<double, 3> angle_shares(const Mesh& mesh) {
  std::array<double, 3> counts{0, 0, 0};
  double corners = 0;
  for (auto f : mesh.faces()) {
    std::vector<std::pair<double, double>> p;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      p.emplace_back(CGAL::to_double(mesh.point(v).x()), CGAL::to_double(mesh.point(v).y()));
    for (std::size_t k = 0; k < p.size(); ++k) {
      const auto &a = p[(k + p.size() - 1) % p.size()], &b = p[k], &c = p[(k + 1) % p.size()];
      const double ux = a.first - b.first, uy = a.second - b.second, vx = c.first - b.first, vy = c.second - b.second;
      const double angle = std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy) * 180 / 3.14159265358979323846;
      counts[0] += angle < 10;
      counts[1] += angle < 20;
      counts[2] += angle > 150;
      corners += 1;
    }
  }
  for (double& c : counts) c /= std::max(1.0, corners);
  return counts;
}

template <class Mesh>
double row(const std::string& image, const std::string& method, const std::string& parameters, const Mesh& mesh,
           const phasemesh::Category_runs& runs, double seconds) {
  const phasemesh::Skeleton_statistics s = phasemesh::skeleton_statistics(mesh, runs);
  const auto shares = angle_shares(mesh);
  std::printf("%s,%s,%s,%zu,%zu,%.6f,%zu,%.3f,%.3f,%.5f,%.5f,%.6f,%.5f,%.5f,%.5f\n", image.c_str(), method.c_str(),
              parameters.c_str(), s.elements, s.triangles + 2 * s.quads, s.homogeneity_index, s.below_0_9,
              s.min_angle_deg, s.max_angle_deg, s.mean_shape_energy, s.max_shape_energy, seconds, shares[0],
              shares[1], shares[2]);
  std::fflush(stdout);
  return s.homogeneity_index;
}

/// The image with its 4-connected components smaller than `fraction` of its
/// area given to the neighbouring category they share the most boundary
/// with (smallest first, one pass).
phasemesh::Label_image denoised(const phasemesh::Label_image& image, double fraction) {
  const std::size_t w = image.width(), h = image.height();
  std::vector<phasemesh::Label_image::Category> c = image.categories();
  std::vector<long> component(w * h, -1);
  std::vector<std::vector<std::size_t>> members;
  for (std::size_t start = 0; start < w * h; ++start) {
    if (component[start] >= 0) continue;
    members.emplace_back();
    std::vector<std::size_t> stack{start};
    component[start] = long(members.size() - 1);
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      members.back().push_back(p);
      const std::size_t i = p % w, j = p / w;
      const std::size_t next[4] = {i > 0 ? p - 1 : p, i + 1 < w ? p + 1 : p, j > 0 ? p - w : p, j + 1 < h ? p + w : p};
      for (std::size_t q : next)
        if (component[q] < 0 && c[q] == c[p]) {
          component[q] = component[p];
          stack.push_back(q);
        }
    }
  }
  std::vector<std::size_t> order(members.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return members[a].size() < members[b].size(); });
  const double largest = fraction * double(w * h);
  for (std::size_t k : order) {
    if (double(members[k].size()) >= largest) break;
    std::map<phasemesh::Label_image::Category, std::size_t> shared;
    const auto own = c[members[k].front()];
    for (std::size_t p : members[k]) {
      const std::size_t i = p % w, j = p / w;
      if (i > 0 && c[p - 1] != own) ++shared[c[p - 1]];
      if (i + 1 < w && c[p + 1] != own) ++shared[c[p + 1]];
      if (j > 0 && c[p - w] != own) ++shared[c[p - w]];
      if (j + 1 < h && c[p + w] != own) ++shared[c[p + w]];
    }
    if (shared.empty()) continue;
    const auto to = std::max_element(shared.begin(), shared.end(), [](const auto& a, const auto& b) { return a.second < b.second; })->first;
    for (std::size_t p : members[k]) c[p] = to;
  }
  phasemesh::Label_image out(w, h, std::move(c));
  out.set_physical_size(image.physical_width(), image.physical_height());
  std::vector<std::uint32_t> colours = image.category_colours(); // (the top category may have gone)
  if (!colours.empty()) {
    colours.resize(out.number_of_categories());
    out.set_category_colours(colours);
  }
  return out;
}

} // namespace

/// Every row of one image (see the file comment); pictures of the mesh at
/// Mesh_2's 1-pixel level, of that Mesh_2 run and of Auto's paper run go to
/// `pictures` (if not empty).
void compare(const phasemesh::Label_image& image, const std::string& name, bool quick, int repeats,
             const std::string& pictures) {
  namespace params = phasemesh::parameters;
  using Mesh = phasemesh::Skeleton<Epick>;
  const phasemesh::Category_runs runs(image);
  const double unit = double(image.width()) / 484.0, maxscale = 60 * unit;
  const std::vector<double> minscales = quick ? std::vector<double>{20, 10, 5} : std::vector<double>{20, 10, 5, 2.5};
  const std::vector<double> thresholds = quick ? std::vector<double>{0.9, 0.97} : std::vector<double>{0.9, 0.95, 0.98};
  char p[200];
  auto picture = [&](const Mesh& mesh, const std::string& what) {
    if (pictures.empty()) return;
    phasemesh::Svg_options svg;
    svg.width_px = 300;
    const std::string stem = std::filesystem::path(name).stem().string();
    phasemesh::write_png(pictures + "/cmp-" + stem + "-" + what + ".png", mesh, image, svg);
  };
  double auto_paper_index = 0;
  for (double m : minscales)
    for (double t : thresholds) {
      Mesh mesh;
      const double seconds = median_seconds<Mesh>(repeats, [&] {
        Mesh out;
        phasemesh::auto_skeleton(out, runs, params::maxscale(maxscale).minscale(m * unit).threshold(t));
        return out;
      }, mesh);
      std::snprintf(p, sizeof(p), "maxscale %.4g minscale %.4g threshold %.2f", maxscale, m * unit, t);
      const double h = row(name, "phasemesh_epick", p, mesh, runs, seconds);
      if (m == 20 && t == 0.9) {
        auto_paper_index = h;
        picture(mesh, "auto");
      }
    }
  {
    using Exact_mesh = phasemesh::Skeleton<Epeck>;
    Exact_mesh mesh;
    const double seconds = median_seconds<Exact_mesh>(quick ? 1 : repeats, [&] {
      Exact_mesh out;
      phasemesh::auto_skeleton(out, runs, params::maxscale(maxscale).minscale(20 * unit).threshold(0.9));
      return out;
    }, mesh);
    std::snprintf(p, sizeof(p), "maxscale %.4g minscale %.4g threshold 0.90", maxscale, 20 * unit);
    row(name, "phasemesh_epeck", p, mesh, runs, seconds);
  }
  auto mesh_row = [&](double target, double max_size, const char* method) {
    Mesh mesh;
    const double seconds = median_seconds<Mesh>(repeats, [&] {
      Mesh out;
      if (max_size > 0) phasemesh::mesh_image(out, runs, params::homogeneity(target).max_size(max_size));
      else phasemesh::mesh_image(out, runs, params::homogeneity(target));
      return out;
    }, mesh);
    if (max_size > 0) std::snprintf(p, sizeof(p), "homogeneity %.6g max_size %.4g", target, max_size);
    else std::snprintf(p, sizeof(p), "homogeneity %.6g", target);
    row(name, method, p, mesh, runs, seconds);
    return mesh;
  };
  const std::vector<double> tolerances = quick ? std::vector<double>{0, 1, 2} : std::vector<double>{0, 0.5, 1, 2, 3};
  for (double tol : tolerances) {
    Mesh mesh;
    const double seconds = median_seconds<Mesh>(repeats, [&] {
      Mesh out;
      phasemesh::mesh_2_baseline(out, runs, params::max_size(maxscale).simplification_tolerance(tol));
      return out;
    }, mesh);
    std::snprintf(p, sizeof(p), "size %.4g shape 0.125%s", maxscale,
                  tol > 0 ? (" tolerance " + std::to_string(tol).substr(0, 3) + " px").c_str() : " merged runs");
    const double h = row(name, tol > 0 ? "mesh_2_simplified_" + std::to_string(tol).substr(0, 3) + "px" : "mesh_2_exact", p,
                         mesh, runs, seconds);
    // phasemesh's mesh at this row's homogeneity and size bound
    const Mesh ours = mesh_row(std::min(1.0, h), maxscale, "phasemesh_mesh");
    if (tol == 1) {
      picture(mesh, "mesh2");
      picture(ours, "mesh");
    }
  }
  for (double target : {0.95, 0.98, 0.99, 0.995, 0.999, 1.0}) mesh_row(target, maxscale, "phasemesh_mesh");
  mesh_row(auto_paper_index, maxscale, "phasemesh_mesh_at_auto");
  for (double target : {0.95, 0.98, 0.99, 0.995, 0.999, 1.0}) mesh_row(target, 0, "phasemesh_mesh_unbounded");
}

int main(int argc, char** argv) {
  bool quick = false;
  int repeats = 5;
  std::string pictures;
  std::vector<std::string> images;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--repeats" && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else if (a == "--pictures" && i + 1 < argc) pictures = argv[++i];
    else images.push_back(a);
  }
  if (images.empty()) {
    std::cerr << "usage: compare_mesh2 [--quick] [--repeats N] [--pictures DIR] IMAGE...\n";
    return 2;
  }
  std::printf("image,method,parameters,elements,triangles_equivalent,homogeneity_index,below_0.9,min_angle_deg,"
              "max_angle_deg,mean_shape_energy,max_shape_energy,seconds,share_below_10,share_below_20,"
              "share_above_150\n");
  for (const std::string& path : images) {
    try {
      const phasemesh::Label_image image = phasemesh::read_label_image(path);
      const std::string name = std::filesystem::path(path).filename().string();
      compare(image, name, quick, repeats, pictures);
      if (name.rfind("ellipses", 0) == 0)
        compare(denoised(image, 1e-4), std::filesystem::path(name).stem().string() + "-denoised" +
                                          std::filesystem::path(name).extension().string(),
                quick, repeats, pictures);
    } catch (const std::exception& e) {
      std::cerr << "compare_mesh2: " << path << ": " << e.what() << '\n';
      return 1;
    }
  }
  return 0;
}
