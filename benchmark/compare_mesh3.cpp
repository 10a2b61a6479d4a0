// benchmark/compare_mesh3.cpp -- phasemesh's 3D meshes (auto3d, mesh3d) against CGAL Mesh_3
// meshing the same labelled volume (the peer a CGAL user would pick:
// Labeled_mesh_domain_3::create_labeled_image_mesh_domain + make_mesh_3, with
// its default perturbation and sliver exudation).
//
//   compare_mesh3 auto3d VOLUME [MAXSCALE MINSCALE]
//   compare_mesh3 mesh3d VOLUME HOMOGENEITY
//   compare_mesh3 mesh3 VOLUME FACET_SIZE FACET_DISTANCE CELL_SIZE
//
// VOLUME is anything read_label_volume_3 reads (its categories as they are;
// a raw .json header's bytes are labels). Sizes are in voxels. Prints one
// JSON line: method, volume, parameters, tetrahedra, the volume-weighted
// homogeneity index measured with phasemesh's category volumes (Epick) over
// the tetrahedra of both, the same over the box (sum V_e H_e / the box's
// volume: Mesh_3 rounds the box's edges and corners, and what it leaves out
// counts as missed), the smallest and largest dihedral angle, the volume the
// tetrahedra cover against the box's, seconds (the meshing alone,
// not reading or measuring) and the process's peak resident memory. One run
// per process, so that the peak memory is the method's; scripts/benchmark
// runs the sweeps.
//
// Mesh_3 sees the volume as CGAL's Image_3 samples it: a voxel's value at its
// centre and labelled trilinear interpolation between centres. To mesh the
// whole box [0, n] of phasemesh's voxels (voxel i covering [i, i + 1]), the
// image is padded with one layer of "outside" (label 0) all round, every
// category shifted to label c + 1, and translated by -1/2 voxel: the
// boundary between the outside layer and the first voxel then lies on the
// box's face, as phasemesh's does.
#include <phasemesh/auto_skeleton_3.h>
#include <phasemesh/category_volumes_3.h>
#include <phasemesh/energy_3.h>
#include <phasemesh/io/read_volume_3.h>
#include <phasemesh/mesh_volume_3.h>
#include <phasemesh/skeleton_statistics_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>

#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Clock = std::chrono::steady_clock;

double peak_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

/// The homogeneity index, angles and covered volume of tetrahedra given as
/// point quadruples (positively oriented), measured over `runs`.
template <class Point>
nlohmann::ordered_json measure(const std::vector<std::array<Point, 4>>& tetrahedra, const phasemesh::Voxel_runs_3& runs) {
  double volume = 0, weighted = 0, min_dihedral = 180, max_dihedral = 0;
  std::size_t illegal = 0;
  for (const auto& t : tetrahedra) {
    for (double a : phasemesh::dihedral_angles_3(t[0], t[1], t[2], t[3])) {
      min_dihedral = std::min(min_dihedral, a);
      max_dihedral = std::max(max_dihedral, a);
    }
    if (phasemesh::is_illegal_tetrahedron(t[0], t[1], t[2], t[3])) {
      ++illegal;
      continue;
    }
    const double v = CGAL::to_double(phasemesh::signed_volume_3(t[0], t[1], t[2], t[3]));
    volume += v;
    weighted += v * phasemesh::homogeneity_3(runs, t[0], t[1], t[2], t[3]).homogeneity;
  }
  const auto& size = runs.physical_size();
  nlohmann::ordered_json j;
  j["tetrahedra"] = tetrahedra.size();
  j["illegal"] = illegal;
  j["homogeneity_index"] = volume > 0 ? weighted / volume : 0.0;
  j["min_dihedral_deg"] = min_dihedral;
  j["max_dihedral_deg"] = max_dihedral;
  j["covered_volume"] = volume / (size[0] * size[1] * size[2]);
  // The share of the box's volume that lies in a tetrahedron's dominant
  // category: a part of the box no tetrahedron covers counts as missed.
  j["box_homogeneity"] = weighted / (size[0] * size[1] * size[2]);
  return j;
}

/// measure() of a phasemesh skeleton, with the meshing's seconds.
nlohmann::ordered_json measure_skeleton(const phasemesh::Skeleton_3<K>& s, const phasemesh::Voxel_runs_3& runs,
                                        double seconds) {
  std::vector<std::array<K::Point_3, 4>> tetrahedra;
  for (const auto& t : s.elements()) tetrahedra.push_back({s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3])});
  nlohmann::ordered_json j = measure(tetrahedra, runs);
  j["seconds"] = seconds;
  return j;
}

nlohmann::ordered_json run_auto3d(const phasemesh::Voxel_runs_3& runs, int argc, char** argv) {
  namespace np = phasemesh::parameters;
  phasemesh::Skeleton_3<K> s;
  const auto start = Clock::now();
  if (argc > 4) phasemesh::auto_skeleton_3(s, runs, np::maxscale(std::stod(argv[3])).minscale(std::stod(argv[4])));
  else phasemesh::auto_skeleton_3(s, runs);
  return measure_skeleton(s, runs, std::chrono::duration<double>(Clock::now() - start).count());
}

nlohmann::ordered_json run_mesh3d(const phasemesh::Voxel_runs_3& runs, double homogeneity) {
  phasemesh::Skeleton_3<K> s;
  const auto start = Clock::now();
  phasemesh::mesh_volume_3(s, runs, phasemesh::parameters::homogeneity(homogeneity));
  return measure_skeleton(s, runs, std::chrono::duration<double>(Clock::now() - start).count());
}

nlohmann::ordered_json run_mesh3(const phasemesh::Label_volume_3& volume, const phasemesh::Voxel_runs_3& runs,
                                 double facet_size, double facet_distance, double cell_size) {
  using Domain = CGAL::Labeled_mesh_domain_3<K>;
  using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
  using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
  using Criteria = CGAL::Mesh_criteria_3<Tr>;
  namespace params = CGAL::parameters;
  const std::size_t nx = volume.width(), ny = volume.height(), nz = volume.depth();
  const double vx = volume.physical_width() / double(nx), vy = volume.physical_height() / double(ny),
               vz = volume.physical_depth() / double(nz);
  _image* image = _createImage(nx + 2, ny + 2, nz + 2, 1, vx, vy, vz, 1, WK_FIXED, SGN_UNSIGNED);
  auto* data = static_cast<unsigned char*>(image->data);
  std::memset(data, 0, (nx + 2) * (ny + 2) * (nz + 2));
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        data[(i + 1) + (nx + 2) * ((j + 1) + (ny + 2) * (k + 1))] =
            static_cast<unsigned char>(volume.category(i, j, k) + 1);
  image->tx = float(-0.5 * vx);
  image->ty = float(-0.5 * vy);
  image->tz = float(-0.5 * vz);
  CGAL::Image_3 cgal_image(image);
  const auto start = Clock::now();
  const Domain domain = Domain::create_labeled_image_mesh_domain(cgal_image);
  const Criteria criteria(params::facet_angle = 30, params::facet_size = facet_size * vx,
                          params::facet_distance = facet_distance * vx, params::cell_radius_edge_ratio = 3,
                          params::cell_size = cell_size * vx);
  const C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::vector<std::array<K::Point_3, 4>> tetrahedra;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    std::array<K::Point_3, 4> t;
    for (int v = 0; v < 4; ++v) {
      const auto& p = c3t3.triangulation().point(c, v);
      t[v] = K::Point_3(p.x(), p.y(), p.z());
    }
    tetrahedra.push_back(t);
  }
  nlohmann::ordered_json j = measure(tetrahedra, runs);
  j["seconds"] = seconds;
  return j;
}

} // namespace

int main(int argc, char** argv) {
  const std::string method = argc > 1 ? argv[1] : "";
  if (argc < 3 || (method != "auto3d" && method != "mesh3d" && method != "mesh3") ||
      (method == "mesh3" && argc != 6) || (method == "mesh3d" && argc != 4)) {
    std::fprintf(stderr, "usage: compare_mesh3 auto3d VOLUME [MAXSCALE MINSCALE]\n"
                         "       compare_mesh3 mesh3d VOLUME HOMOGENEITY\n"
                         "       compare_mesh3 mesh3 VOLUME FACET_SIZE FACET_DISTANCE CELL_SIZE\n");
    return 2;
  }
  try {
    const phasemesh::Label_volume_3 volume = phasemesh::read_label_volume_3(std::vector<std::string>{argv[2]});
    const phasemesh::Voxel_runs_3 runs(volume);
    nlohmann::ordered_json row;
    row["method"] = method;
    row["volume"] = argv[2];
    row["parameters"] = std::vector<std::string>(argv + 3, argv + argc);
    const nlohmann::ordered_json result =
        method == "auto3d"   ? run_auto3d(runs, argc, argv)
        : method == "mesh3d" ? run_mesh3d(runs, std::stod(argv[3]))
                             : run_mesh3(volume, runs, std::stod(argv[3]), std::stod(argv[4]), std::stod(argv[5]));
    for (const auto& [key, value] : result.items()) row[key] = value;
    row["peak_mib"] = peak_mib();
    std::cout << row.dump() << std::endl;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_mesh3: %s\n", e.what());
    return 1;
  }
  return 0;
}
