// phasemesh/mesh_volume_3.h -- the volume mesh: a tetrahedral mesh of a label
// volume that reaches a homogeneity target with few tetrahedra and a
// guaranteed angle floor (phasemesh's own method, not OOF3D's; doc/
// mesh_volume_3.md explains it and why).
//
//   mesh_volume_3(skeleton, runs, np) -> Mesh_volume_3_report
//   mesh_volume_3(skeleton, volume, np)   (any VolumeSamplingTraits model)
//
// Replaces the content of `skeleton` with a mesh made so:
// 1. A grid of boxes over the volume's box, each cut into the six Kuhn
//    tetrahedra around its main diagonal. Two grids are tried: the
//    "aligned" one, cubes of g voxels with g the largest power of two that
//    divides every side's voxel count (at most the size bound and at most
//    2^18 cubes), whose bisections fall on voxel planes; and the "coarse"
//    one, boxes as near cubes as the sides allow, at most the size bound
//    (default: the box's shortest side). Each is refined (step 2) and the
//    mesh with fewer tetrahedra is kept (ties: the aligned one); the second
//    grid is given up as soon as it has more than the first's.
// 2. Maubach's newest-vertex bisection (internal/kuhn_bisection_3.h), the
//    tetrahedron with the largest impurity (1 - H) V first, each with the
//    closure that keeps the mesh conforming, until the volume-weighted
//    homogeneity index sum V H / box volume reaches `homogeneity`.
//    Bisection makes only three shapes of tetrahedra from a Kuhn cube
//    (dihedral angles 45-120 degrees on cubic cells, in proportion on
//    others), so no sliver can appear.
// 3. With move_nodes (the default), the bisection first stops at an index
//    whose deficit 1 - index is 8 times the target's; at each stop, the
//    nodes of heterogeneous tetrahedra move onto the transition points of
//    their segments where that raises sum V H and keeps every dihedral angle
//    of their tetrahedra within [min_dihedral, 180 - min_dihedral] and no
//    edge longer than max_size (internal/volume_mesh_moves_3.h, two
//    passes). The first mesh that reaches the target is the grid's (the
//    bisection is one sequence: an earlier stop has fewer tetrahedra).
//    The next stop is the factor of the list 6, 4, 3, 2, 1.75, 1.5, 1.3,
//    1.15, 1 that the last stop predicts: the moves cut the deficit by a
//    ratio r there, and the next factor is the largest at most 1.25 / r
//    (and at least half the last one's). A second grid is given up at a
//    stop that a stop of the first dominates (no more tetrahedra, no lower
//    index).
// H is measured exactly (phasemesh/category_volumes_3.h). Every element's
// homogeneity, category and shape energy are written; the box's named
// boundaries are named (as make_grid_skeleton_3's).
//
// Named parameters:
// - homogeneity: double in (0, 1], the index the mesh reaches at least;
//   default 0.98;
// - min_dihedral: double in [0, 45] degrees, the smallest dihedral angle the
//   mesh must have; default 10; a mesh that would have a smaller one (boxes
//   made too flat by anisotropic voxels or a flat box) is refused;
// - max_size: double > 0, in `units`: the longest edge of any tetrahedron at
//   most this; default: no bound but the box's shortest side for the boxes;
// - move_nodes: bool, default true (step 3); false keeps the bisection's
//   shapes (45-120 degrees on cubic voxels) at the price of more tetrahedra;
// - units: Length_unit_3::voxel (default: the smallest voxel edge), physical
//   or fractional (of the box's longest side), for max_size;
// - visitor: a Modifier_visitor (phasemesh/modifier_visitor.h): started,
//   progress (every 4096 bisections, with the number of tetrahedra) and
//   finished, once per grid tried.
//
// The index reached is at least `homogeneity` less
// volume_homogeneity_tolerance (1e-12, the round-off of its sum).
//
// Throws Invalid_parameter, leaving `skeleton` untouched, for parameters out
// of range, a target that bisection cannot reach above an edge of 1/8 voxel
// (the message gives the index reached), a mesh that would exceed
// max_volume_mesh_elements tetrahedra or break the angle floor.
#ifndef PHASEMESH_MESH_VOLUME_3_H
#define PHASEMESH_MESH_VOLUME_3_H

#include <phasemesh/category_volumes_3.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/grid_skeleton_3.h>
#include <phasemesh/internal/kuhn_bisection_3.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/volume_mesh_moves_3.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/refine_3.h>
#include <phasemesh/skeleton_3.h>
#include <phasemesh/skeleton_statistics_3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace phasemesh {

/// The most tetrahedra mesh_volume_3 makes (2^25, about 6 GB of work).
constexpr std::size_t max_volume_mesh_elements = std::size_t(1) << 25;

/// How far below the target mesh_volume_3's homogeneity index may come out:
/// the round-off of the index's sum over the tetrahedra.
constexpr double volume_homogeneity_tolerance = 1e-12;

/// What mesh_volume_3 did.
struct Mesh_volume_3_report {
  std::array<std::size_t, 3> grid = {1, 1, 1}; ///< the boxes of the grid kept
  bool aligned = false;                       ///< whether it was the aligned grid
  std::size_t grids_tried = 0;
  double seconds = 0;
  Skeleton_statistics_3 statistics; ///< of the mesh returned
};

namespace internal {

struct Mesh_volume_3_reads : Reads<internal_np::homogeneity_t, internal_np::min_dihedral_t, internal_np::max_size_t,
                                   internal_np::units_t, internal_np::move_nodes_t, CGAL::internal_np::visitor_t> {};

/// The grids mesh_volume_3 tries, for a longest box edge of `box_edge`
/// physical units: the aligned one (if any) and the coarse one.
inline std::vector<std::pair<std::array<std::size_t, 3>, bool>> volume_mesh_grids(const Voxel_runs_3& runs,
                                                                                  double box_edge) {
  const auto& size = runs.physical_size();
  const std::array<std::size_t, 3> n = {runs.width(), runs.height(), runs.depth()};
  std::vector<std::pair<std::array<std::size_t, 3>, bool>> grids;
  // Aligned: cubes of g voxels, g a power of two dividing every side.
  std::size_t g = 1;
  while (n[0] % (2 * g) == 0 && n[1] % (2 * g) == 0 && n[2] % (2 * g) == 0) g *= 2;
  auto fits = [&](std::size_t cells) {
    for (int a = 0; a < 3; ++a)
      if (size[a] / double(n[a]) * double(cells) > box_edge * (1 + 1e-12)) return false;
    return true;
  };
  while (g > 1 && !fits(g)) g /= 2;
  if (fits(g)) {
    const std::array<std::size_t, 3> cubes = {n[0] / g, n[1] / g, n[2] / g};
    if (double(cubes[0]) * double(cubes[1]) * double(cubes[2]) <= double(std::size_t(1) << 18))
      grids.push_back({cubes, true});
  }
  // Coarse: boxes as near cubes as the sides allow, edges at most box_edge.
  const double shortest = std::min({size[0], size[1], size[2]});
  const double edge = std::min(box_edge, shortest);
  std::array<std::size_t, 3> cubes{};
  for (int a = 0; a < 3; ++a)
    cubes[a] = std::max<std::size_t>({1, std::size_t(std::llround(size[a] / edge)),
                                      std::size_t(std::ceil(size[a] / box_edge * (1 - 1e-12)))});
  if (grids.empty() || grids.front().first != cubes) grids.push_back({cubes, false});
  return grids;
}

} // namespace internal

/// Meshes `runs` (see the file comment).
template <class K, class NamedParameters = parameters::Default_named_parameters>
Mesh_volume_3_report mesh_volume_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                                   const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Mesh_volume_3_reads>(np);
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Clock = std::chrono::steady_clock;
  const double homogeneity = choose_parameter(get_parameter(np, internal_np::homogeneity), 0.98);
  const double min_dihedral = choose_parameter(get_parameter(np, internal_np::min_dihedral), 10.0);
  const double max_size =
      choose_parameter(get_parameter(np, internal_np::max_size), std::numeric_limits<double>::infinity());
  const Length_unit_3 units = choose_parameter(get_parameter(np, internal_np::units), Length_unit_3::voxel);
  const bool move_nodes = choose_parameter(get_parameter(np, internal_np::move_nodes), true);
  static_assert(std::is_same<std::decay_t<decltype(units)>, Length_unit_3>::value,
                "mesh_volume_3's units are a Length_unit_3");
  auto visitor = choose_parameter(get_parameter(np, CGAL::internal_np::visitor), Modifier_visitor());
  auto& v = internal::unwrap_visitor(visitor);
  if (!(homogeneity > 0 && homogeneity <= 1)) throw Invalid_parameter("mesh_volume_3: the homogeneity must be in (0, 1]");
  if (!(min_dihedral >= 0 && min_dihedral <= 45))
    throw Invalid_parameter("mesh_volume_3: the smallest dihedral angle must be in [0, 45] degrees");
  if (!(max_size > 0) || std::isnan(max_size))
    throw Invalid_parameter("mesh_volume_3: max_size must be a number > 0");
  if (runs.width() == 0 || runs.height() == 0 || runs.depth() == 0)
    throw Invalid_parameter("mesh_volume_3 needs a volume with voxels");
  const auto& size = runs.physical_size();
  const std::array<double, 3> voxel = {size[0] / double(runs.width()), size[1] / double(runs.height()),
                                       size[2] / double(runs.depth())};
  const double smallest_voxel = std::min({voxel[0], voxel[1], voxel[2]});
  const double unit = units == Length_unit_3::voxel      ? smallest_voxel
                      : units == Length_unit_3::physical ? 1.0
                                                         : std::max({size[0], size[1], size[2]});
  // A Kuhn box's longest edge is its diagonal: the boxes' edges at most max_size / sqrt(3).
  const double max_edge = max_size * unit; // physical
  const double box_edge = max_edge / std::sqrt(3.0);
  if (box_edge < smallest_voxel / 8)
    throw Invalid_parameter("mesh_volume_3: max_size must allow edges of at least 1/8 voxel (sqrt(3)/8 voxel in "
                            "these units: " + std::to_string(std::sqrt(3.0) / 8 * smallest_voxel / unit) + ")");
  const double min_edge = smallest_voxel / 8;
  const double goal_index = homogeneity;

  const auto start = Clock::now();
  Mesh_volume_3_report report;
  std::optional<Skeleton_3<K>> best;
  std::string failure;
  double best_index = 0;
  std::vector<std::pair<std::size_t, double>> first_stops; // the first grid's: tetrahedra, index
  for (const auto& [cubes, aligned] : internal::volume_mesh_grids(runs, box_edge)) {
    if (double(cubes[0]) * double(cubes[1]) * double(cubes[2]) * 6 > double(max_volume_mesh_elements))
      continue;
    ++report.grids_tried;
    v.started("mesh_volume_3");
    internal::Kuhn_bisection_3<K> mesher(runs, cubes);
    auto progress = [&](std::size_t n) { v.progress("mesh_volume_3", n, 0); };
    // A grid that needs more tetrahedra than the best so far is given up.
    const std::size_t give_up = best ? best->number_of_elements() : std::numeric_limits<std::size_t>::max();
    // With node moves: bisect to a lower index first (the deficit 1 - index
    // `factor` times the target's), move the nodes, and stop if that reaches
    // the target; else bisect further, to a factor the last stop predicts.
    // The bisection is one sequence, so an earlier stop that reaches the
    // target has fewer tetrahedra; at factor 1 the bisection alone reaches
    // it (moves never lower the index).
    const std::vector<double> factors =
        move_nodes ? std::vector<double>{8, 6, 4, 3, 2, 1.75, 1.5, 1.3, 1.15, 1} : std::vector<double>{1};
    const double deficit = 1 - goal_index;
    std::optional<Skeleton_3<K>> found;
    Skeleton_statistics_3 statistics;
    bool kept = true;
    for (std::size_t next = 0; next < factors.size();) {
      const double factor = factors[next];
      const double step_goal = std::max(0.0, 1 - deficit * factor) * mesher.box_volume();
      for (int round = 0; round < 3 && kept; ++round) {
        // Aim a hair above the goal: the running sum drifts by round-off.
        kept = mesher.refine(step_goal * (1 + 1e-12) + 1e-300, min_edge, max_volume_mesh_elements, give_up, progress);
        if (mesher.recompute_weighted() >= step_goal) break;
      }
      if (!kept) break;
      const double bisected = 1 - mesher.recompute_weighted() / mesher.box_volume(); // its deficit
      Skeleton_3<K> s = mesher.skeleton();
      if (move_nodes) internal::move_volume_mesh_nodes(s, runs, std::max(min_dihedral, 1e-9), max_edge, 2);
      statistics = skeleton_statistics_3(s);
      best_index = std::max(best_index, statistics.homogeneity_index);
      // The index's sum has the round-off of the volumes (1 - 1e-16 for a
      // mesh of elements all of H = 1): within the tolerance is reached.
      if (statistics.homogeneity_index >= goal_index - volume_homogeneity_tolerance) {
        found = std::move(s);
        break;
      }
      // A later grid dominated at a stop by a stop of the first grid (no
      // more tetrahedra, no lower index) is given up.
      if (report.grids_tried == 1)
        first_stops.push_back({s.number_of_elements(), statistics.homogeneity_index});
      else if (std::any_of(first_stops.begin(), first_stops.end(), [&](const auto& f) {
                 return f.first <= s.number_of_elements() && f.second >= statistics.homogeneity_index;
               }))
        break;
      // The next stop: the moves took the deficit from `bisected` to
      // 1 - index, a ratio r; the next factor is the largest one of the
      // list below this stop's deficit (else the mesh would be this one),
      // at most 1.25 / r (the same ratio would just reach the target at
      // 1 / r; 1.25: the moves gain more on finer meshes) unless that is
      // below half this factor (a coarse mesh's moves say little).
      const double moved = 1 - statistics.homogeneity_index;
      const double reach =
          std::max(factor / 2, moved > 0 && bisected > 0 ? 1.25 * bisected / moved : 1.0);
      ++next;
      while (next + 1 < factors.size() &&
             (factors[next] * deficit >= bisected * (1 - 1e-12) || factors[next] > reach))
        ++next;
    }
    v.finished("mesh_volume_3");
    if (!kept || !found) continue;
    if (best && found->number_of_elements() >= best->number_of_elements()) continue;
    if (statistics.min_dihedral_deg < min_dihedral) {
      failure = "its smallest dihedral angle would be " + std::to_string(statistics.min_dihedral_deg) +
                " degrees (the boxes' shape follows the voxels' and the box's aspect)";
      continue;
    }
    best = std::move(found);
    report.grid = cubes;
    report.aligned = aligned;
    report.statistics = statistics;
  }
  if (!best) {
    if (!failure.empty()) throw Invalid_parameter("mesh_volume_3: no mesh with every dihedral angle at least " +
                                                  std::to_string(min_dihedral) + " degrees: " + failure);
    throw Invalid_parameter("mesh_volume_3: the homogeneity " + std::to_string(homogeneity) +
                            " cannot be reached with edges of at least 1/8 voxel (reached " +
                            std::to_string(best_index) + ")");
  }
  internal::name_box_boundaries(*best);
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  skeleton.swap(*best);
  return report;
}

/// mesh_volume_3 over a volume: the same, with Voxel_runs_3(volume).
template <class K, class Volume, class NamedParameters = parameters::Default_named_parameters,
          class = std::enable_if_t<!std::is_same<Volume, Voxel_runs_3>::value>>
Mesh_volume_3_report mesh_volume_3(Skeleton_3<K>& skeleton, const Volume& volume,
                                   const NamedParameters& np = parameters::default_values()) {
  return mesh_volume_3(skeleton, Voxel_runs_3(volume), np);
}

} // namespace phasemesh

#endif // PHASEMESH_MESH_VOLUME_3_H
