// phasemesh/skeleton_statistics_3.h -- the numbers that describe a 3D
// skeleton over its volume (the 3D counterpart of skeleton_statistics.h).
//
//   skeleton_statistics_3(skeleton)        -> Skeleton_statistics_3
//   skeleton_statistics_3(skeleton, runs)  -> Skeleton_statistics_3
//
// - homogeneity_index: the volume-weighted mean homogeneity of the legal
//   tetrahedra, sum V_e H_e / sum V_e (illegal ones have no homogeneity);
// - mean and largest OOF3D shape energy (energy_3.h) over all tetrahedra;
// - the smallest and largest dihedral angle, in degrees, over all;
// - the number of illegal tetrahedra (is_illegal_tetrahedron).
// The first form reads each element's stored homogeneity (written by
// update_homogeneity_3 and every 3D modifier) and throws Invalid_parameter
// if one is not computed (NaN); the second measures them over `runs`
// without writing them (Invalid_parameter if `runs` is not a volume of the
// skeleton's box).
#ifndef PHASEMESH_SKELETON_STATISTICS_3_H
#define PHASEMESH_SKELETON_STATISTICS_3_H

#include <phasemesh/category_volumes_3.h>
#include <phasemesh/energy_3.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/skeleton_3.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

namespace phasemesh {

/// What skeleton_statistics_3 reports.
struct Skeleton_statistics_3 {
  std::size_t nodes = 0, elements = 0, illegal = 0;
  double volume = 0;            ///< of the legal tetrahedra
  double homogeneity_index = 0; ///< volume-weighted, over the legal tetrahedra (0 if none)
  double mean_shape_energy = 0, max_shape_energy = 0;
  double min_dihedral_deg = 180, max_dihedral_deg = 0;
};

namespace internal {

template <class K, class Homogeneity>
Skeleton_statistics_3 statistics_3(const Skeleton_3<K>& s, const Homogeneity& homogeneity) {
  Skeleton_statistics_3 r;
  r.nodes = s.number_of_nodes();
  r.elements = s.number_of_elements();
  double weighted = 0, shape_sum = 0;
  r.max_shape_energy = r.elements ? -std::numeric_limits<double>::infinity() : 0.0;
  for (std::uint32_t e = 0; e < s.number_of_elements(); ++e) {
    const auto& t = s.element(e);
    const auto &p0 = s.point(t[0]), &p1 = s.point(t[1]), &p2 = s.point(t[2]), &p3 = s.point(t[3]);
    const double energy = Oof3d_shape_energy_3()(p0, p1, p2, p3);
    shape_sum += energy;
    r.max_shape_energy = std::max(r.max_shape_energy, energy);
    for (double a : dihedral_angles_3(p0, p1, p2, p3)) {
      r.min_dihedral_deg = std::min(r.min_dihedral_deg, a);
      r.max_dihedral_deg = std::max(r.max_dihedral_deg, a);
    }
    if (is_illegal_tetrahedron(p0, p1, p2, p3)) {
      ++r.illegal;
      continue;
    }
    const double v = CGAL::to_double(signed_volume_3(p0, p1, p2, p3));
    r.volume += v;
    weighted += v * homogeneity(e);
  }
  r.homogeneity_index = r.volume > 0 ? weighted / r.volume : 0.0;
  r.mean_shape_energy = r.elements ? shape_sum / double(r.elements) : 0.0;
  return r;
}

} // namespace internal

/// The statistics of `skeleton` from its stored homogeneities (see the file
/// comment).
template <class K>
Skeleton_statistics_3 skeleton_statistics_3(const Skeleton_3<K>& skeleton) {
  for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e)
    if (std::isnan(skeleton.homogeneity(e)) && !is_illegal_tetrahedron(skeleton.point(skeleton.element(e)[0]),
                                                                       skeleton.point(skeleton.element(e)[1]),
                                                                       skeleton.point(skeleton.element(e)[2]),
                                                                       skeleton.point(skeleton.element(e)[3])))
      throw Invalid_parameter("skeleton_statistics_3: element " + std::to_string(e) +
                              " has no homogeneity (call update_homogeneity_3 first)");
  return internal::statistics_3(skeleton, [&](std::uint32_t e) { return skeleton.homogeneity(e); });
}

/// The statistics of `skeleton` over `runs`, measuring every homogeneity.
template <class K>
Skeleton_statistics_3 skeleton_statistics_3(const Skeleton_3<K>& skeleton, const Voxel_runs_3& runs) {
  internal::check_volume_of_skeleton(skeleton, runs, "skeleton_statistics_3");
  return internal::statistics_3(skeleton, [&](std::uint32_t e) {
    const auto& t = skeleton.element(e);
    return homogeneity_3(runs, skeleton.point(t[0]), skeleton.point(t[1]), skeleton.point(t[2]), skeleton.point(t[3]))
        .homogeneity;
  });
}

} // namespace phasemesh

#endif // PHASEMESH_SKELETON_STATISTICS_3_H
