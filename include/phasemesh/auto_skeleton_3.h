// phasemesh/auto_skeleton_3.h -- the automatic 3D skeleton: the paper's
// automatic sequence (auto_skeleton.h) carried over to tetrahedra
// (doc/method_3.md section 12). OOF3D has no Auto; this is ours.
//
//   auto_skeleton_3(skeleton, runs, np) -> Auto_skeleton_3_report
//   auto_skeleton_3(skeleton, volume, np)   (any VolumeSamplingTraits model)
//
// Replaces the content of `skeleton` with a skeleton made by this sequence,
// each step's parameters from Auto_steps_3 (named parameter auto_steps):
// 1. "grid": make_grid_skeleton_3 with ceil(n0) cubes along each axis,
//    n0 = size / maxscale clamped below at 1, size the box's extent in the
//    chosen units (voxels, physical units, or 1);
// 2. "refine": nrefine times refine_3 of the heterogeneous tetrahedra
//    (H < threshold), alpha refine_alpha (0.8, the 2D Auto's); nrefine =
//    ceil(max over the axes of log2(n1 / n0)), n1 = size / minscale, with
//    the un-rounded n0 (0 when minscale = maxscale). A bisection halves an
//    edge, as in 2D, so nrefine passes take the heterogeneous tetrahedra
//    from maxscale to minscale;
// 3. "snap refine": one snap_refine_3 of the heterogeneous tetrahedra,
//    min_distance snap_min_distance (default 0.1 of the largest voxel edge,
//    the 2D Auto's tenth of a pixel);
// 4. "rationalize": rationalize_iterations (2) passes of rationalize_3 over
//    every tetrahedron, average energy with alpha 0.8, OOF3D's 15 / 150
//    degrees;
// 5. "pin": pin_internal_boundary_nodes_3;
// 6. "smooth": smooth_3 of all nodes, average energy with alpha 0.3, T 0,
//    5 fixed iterations;
// 7. "unpin": the nodes pinned in step 5 are unpinned (they keep their
//    positions).
// Every randomised step takes random_seed. On return every element's
// homogeneity, category and shape energy are written.
//
// Named parameters:
// - maxscale: double > 0, the largest element size in `units`; default
//   60 S / 484, S = (X Y Z)^(1/3) the geometric mean of the box's sides in
//   those units (the 2D Auto's 60 pixels on a 484-pixel side; default_auto_scales_3);
// - minscale: double in (0, maxscale], default 20 S / 484 (at least 1/16
//   voxel, at most maxscale); below 1/16 voxel is refused;
// - threshold: double in (0, 1], default 0.9;
// - units: Length_unit_3::voxel (default), physical or fractional (the box
//   is then 1 x 1 x 1);
// - auto_steps: Auto_steps_3, every step's parameters;
// - random_seed: unsigned int, default 17 (OOF3D's);
// - visitor: a model of Auto_skeleton_visitor (auto_skeleton.h): step(Auto_step,
//   skeleton) after each step (the step's homogeneity index is measured only
//   when a visitor is given, not counted in `seconds`), and each modifier's
//   started/progress/finished calls.
//
// Throws Invalid_parameter, leaving `skeleton` untouched, for scales that are
// not finite and positive, minscale > maxscale or below 1/16 voxel, a
// threshold outside (0, 1], Auto_steps_3 outside their ranges, or a grid
// over max_grid_nodes nodes. The skeleton is built aside and moved in at the
// end, so it is also untouched if a step or the visitor throws.
#ifndef PHASEMESH_AUTO_SKELETON_3_H
#define PHASEMESH_AUTO_SKELETON_3_H

#include <phasemesh/acceptance_criteria.h>
#include <phasemesh/auto_skeleton.h>
#include <phasemesh/category_volumes_3.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/grid_skeleton_3.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/pin_nodes_3.h>
#include <phasemesh/rationalize_3.h>
#include <phasemesh/refine_3.h>
#include <phasemesh/skeleton_statistics_3.h>
#include <phasemesh/smooth_3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace phasemesh {

/// The parameters of the steps of auto_skeleton_3 (see the file comment).
struct Auto_steps_3 {
  Arrangement arrangement = Arrangement::moderate; ///< the grid's (moderate or middling)
  // Refine and Snap Refine (steps 2 and 3)
  double refine_alpha = 0.8;
  bool snap_refine = true;
  double snap_min_distance = 1.0; ///< largest voxel edges (OOF3D's default)
  // Rationalize (step 4)
  std::size_t rationalize_iterations = 2; ///< 0 skips the step
  Acceptance_criterion rationalize_criterion = Acceptance_criterion::average_energy(0.8);
  Rationalizers_3 rationalizers;
  // Pin, Smooth, Unpin (steps 5-7)
  bool pin_internal_boundary_nodes = true;
  bool smooth = true;
  double smooth_alpha = 0.3;
  Iteration_control smooth_iterations = Iteration_control::fixed(5);

  /// Throws Invalid_parameter for a parameter outside its range.
  void check() const {
    if (arrangement != Arrangement::moderate && arrangement != Arrangement::middling)
      throw Invalid_parameter("auto_skeleton_3: the grid's arrangement is moderate or middling");
    if (!(refine_alpha >= 0 && refine_alpha <= 1) || !(smooth_alpha >= 0 && smooth_alpha <= 1))
      throw Invalid_parameter("auto_skeleton_3: the refine and smooth alphas must be in [0, 1]");
    if (!(snap_min_distance >= 0) || !std::isfinite(snap_min_distance))
      throw Invalid_parameter("auto_skeleton_3: the snap refine minimum distance must be finite and >= 0");
    if (rationalize_iterations > 100)
      throw Invalid_parameter("auto_skeleton_3: at most 100 rationalize iterations");
    rationalize_criterion.check();
    if (rationalize_criterion.limited())
      throw Invalid_parameter("auto_skeleton_3: rationalize_3 takes the average energy or unconditional criterion");
    rationalizers.check();
    smooth_iterations.check();
  }
};

/// What auto_skeleton_3 did.
struct Auto_skeleton_3_report {
  std::array<std::size_t, 3> grid = {1, 1, 1}; ///< cubes along x, y, z
  std::size_t refinements = 0;                ///< nrefine
  std::vector<Auto_step> steps;
  double seconds = 0; ///< the sum of the steps' times
  Skeleton_statistics_3 statistics; ///< of the skeleton returned (not counted in `seconds`)
};

/// The grid and nrefine of auto_skeleton_3.
struct Auto_grid_3 {
  std::array<std::size_t, 3> cubes = {1, 1, 1};
  std::size_t refinements = 0;
};

namespace internal {

/// The box's extent along each axis in `units`, and the smallest voxel edge
/// in those units.
inline std::pair<std::array<double, 3>, double> extent_3(const Voxel_runs_3& runs, Length_unit_3 units) {
  const std::array<double, 3> n = {double(runs.width()), double(runs.height()), double(runs.depth())};
  std::array<double, 3> e = units == Length_unit_3::voxel ? n
                            : units == Length_unit_3::physical ? runs.physical_size()
                                                               : std::array<double, 3>{1.0, 1.0, 1.0};
  double voxel = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) voxel = std::min(voxel, e[a] / n[a]);
  return {e, voxel};
}

} // namespace internal

/// The grid and the number of refinements of auto_skeleton_3 for `runs`,
/// scales in `units` (see the file comment). Throws Invalid_parameter for
/// scales that are not finite and positive, minscale > maxscale or below
/// 1/16 voxel, or a grid over max_grid_nodes nodes.
inline Auto_grid_3 auto_grid_3(const Voxel_runs_3& runs, double maxscale, double minscale, Length_unit_3 units) {
  if (!(maxscale > 0) || !std::isfinite(maxscale) || !(minscale > 0) || !std::isfinite(minscale))
    throw Invalid_parameter("maxscale and minscale must be finite and > 0");
  if (minscale > maxscale) throw Invalid_parameter("minscale must not exceed maxscale");
  const auto [extent, voxel] = internal::extent_3(runs, units);
  if (minscale < voxel / 16)
    throw Invalid_parameter("minscale must be at least 1/16 of a voxel (" + std::to_string(voxel / 16) +
                            " in these units)");
  Auto_grid_3 g;
  double ratio = 0, nodes = 1;
  for (int a = 0; a < 3; ++a) {
    const double n0 = std::max(1.0, extent[a] / maxscale);
    ratio = std::max(ratio, extent[a] / minscale / n0);
    nodes *= std::ceil(n0) + 1;
    g.cubes[a] = std::size_t(std::min(std::ceil(n0), double(max_grid_nodes)));
  }
  if (!(nodes <= double(max_grid_nodes)))
    throw Invalid_parameter("maxscale is too small: the grid would have more than " + std::to_string(max_grid_nodes) +
                            " nodes");
  const double levels = std::log2(ratio), nearest = std::round(levels);
  g.refinements = ratio <= 1 ? 0 : std::size_t(std::abs(levels - nearest) < 1e-12 ? nearest : std::ceil(levels));
  return g;
}

/// The default scales of auto_skeleton_3 in `units`: maxscale 60 S / 484 but
/// at least 4 voxel edges, minscale 20 S / 484 but at least one voxel edge
/// (and at most maxscale), S = (X Y Z)^(1/3), the voxel edge the smallest.
/// The floors matter below S = 32 voxels, where the 2D rule would refine
/// below the voxels (doc/method_3.md section 12).
inline std::pair<double, double> default_auto_scales_3(const Voxel_runs_3& runs, Length_unit_3 units) {
  const auto [e, voxel] = internal::extent_3(runs, units);
  const double side = std::cbrt(e[0] * e[1] * e[2]);
  const double maxscale = std::max(60.0 * side / 484.0, 4 * voxel);
  return {maxscale, std::min(maxscale, std::max(20.0 * side / 484.0, voxel))};
}

namespace internal {

struct Auto_skeleton_3_reads
    : Reads<internal_np::auto_steps_t, internal_np::maxscale_t, internal_np::minscale_t, internal_np::threshold_t,
            internal_np::units_t, CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};

template <class K, class NamedParameters>
Auto_skeleton_3_report auto_skeleton_3_worker(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                                              const NamedParameters& np) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Clock = std::chrono::steady_clock;
  namespace pnp = phasemesh::parameters;

  const Length_unit_3 units = choose_parameter(get_parameter(np, internal_np::units), Length_unit_3::voxel);
  static_assert(std::is_same<std::decay_t<decltype(units)>, Length_unit_3>::value,
                "auto_skeleton_3's units are a Length_unit_3");
  const std::pair<double, double> defaults = default_auto_scales_3(runs, units);
  const double maxscale = choose_parameter(get_parameter(np, internal_np::maxscale), defaults.first);
  const double minscale =
      choose_parameter(get_parameter(np, internal_np::minscale), std::min(maxscale, defaults.second));
  const double threshold = choose_parameter(get_parameter(np, internal_np::threshold), 0.9);
  const Auto_steps_3 steps = choose_parameter(get_parameter(np, internal_np::auto_steps), Auto_steps_3());
  const unsigned int seed =
      static_cast<unsigned int>(choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 17u));
  constexpr bool measure = !parameters::is_default_parameter<NamedParameters, CGAL::internal_np::visitor_t>::value;
  auto visitor = choose_parameter(get_parameter(np, CGAL::internal_np::visitor), Auto_skeleton_visitor());

  if (!(threshold > 0 && threshold <= 1)) throw Invalid_parameter("the threshold must be in (0, 1]");
  steps.check();
  const Auto_grid_3 grid = auto_grid_3(runs, maxscale, minscale, units);

  Auto_skeleton_3_report report;
  report.grid = grid.cubes;
  report.refinements = grid.refinements;

  Skeleton_3<K> work;
  auto start = Clock::now();
  auto finish = [&](const char* name) {
    Auto_step step;
    step.name = name;
    step.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    step.nodes = work.number_of_nodes();
    step.elements = work.number_of_elements();
    if constexpr (measure) step.homogeneity_index = skeleton_statistics_3(work, runs).homogeneity_index;
    internal::report_step(visitor, report, step, work);
    start = Clock::now();
  };
  auto modifier_visitor = std::ref(internal::unwrap_visitor(visitor));

  make_grid_skeleton_3(work, runs, grid.cubes[0], grid.cubes[1], grid.cubes[2],
                       pnp::arrangement(steps.arrangement));
  finish("grid");
  bool measured = false; // every element's homogeneity, category and shape energy written
  const Refinement_targets_3 targets = Refinement_targets_3::heterogeneous_elements(threshold);
  for (std::size_t k = 0; k < grid.refinements; ++k) {
    refine_3(work, runs,
             pnp::refinement_targets(targets).alpha(steps.refine_alpha).random_seed(seed).visitor(modifier_visitor));
    finish("refine");
  }
  if (steps.snap_refine) {
    snap_refine_3(work, runs,
                  pnp::refinement_targets(targets)
                      .alpha(steps.refine_alpha)
                      .min_distance(steps.snap_min_distance)
                      .random_seed(seed)
                      .visitor(modifier_visitor));
    finish("snap refine");
  }
  if (steps.rationalize_iterations > 0) {
    for (std::size_t k = 0; k < steps.rationalize_iterations; ++k)
      rationalize_3(work, runs,
                    pnp::acceptance_criterion(steps.rationalize_criterion)
                        .rationalizers(steps.rationalizers)
                        .random_seed(seed)
                        .visitor(modifier_visitor));
    measured = true;
    finish("rationalize");
  }
  std::vector<std::uint32_t> pinned_here;
  if (steps.pin_internal_boundary_nodes) {
    std::vector<bool> before(work.number_of_nodes());
    for (std::uint32_t n = 0; n < work.number_of_nodes(); ++n) before[n] = work.pinned(n);
    pin_internal_boundary_nodes_3(work, runs);
    for (std::uint32_t n = 0; n < work.number_of_nodes(); ++n)
      if (work.pinned(n) && !before[n]) pinned_here.push_back(n);
    finish("pin");
  }
  if (steps.smooth) {
    smooth_3(work, runs,
             pnp::alpha(steps.smooth_alpha)
                 .iteration_control(steps.smooth_iterations)
                 .random_seed(seed)
                 .visitor(modifier_visitor));
    measured = true;
    finish("smooth");
  }
  if (steps.pin_internal_boundary_nodes) {
    for (std::uint32_t n : pinned_here) work.set_pinned(n, false);
    finish("unpin");
  }
  if (!measured) {
    update_homogeneity_3(work, runs);
    for (std::uint32_t e = 0; e < work.number_of_elements(); ++e) {
      const auto& t = work.element(e);
      work.set_shape_energy(e, Oof3d_shape_energy_3()(work.point(t[0]), work.point(t[1]), work.point(t[2]),
                                                      work.point(t[3])));
    }
  }
  report.statistics = skeleton_statistics_3(work);
  skeleton.swap(work);
  return report;
}

} // namespace internal

/// Makes the automatic 3D skeleton of `runs` (see the file comment).
template <class K, class NamedParameters = parameters::Default_named_parameters>
Auto_skeleton_3_report auto_skeleton_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                                       const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Auto_skeleton_3_reads>(np);
  return internal::auto_skeleton_3_worker(skeleton, runs, np);
}

/// auto_skeleton_3 over a volume: the same, with Voxel_runs_3(volume).
template <class K, class Volume, class NamedParameters = parameters::Default_named_parameters,
          class = std::enable_if_t<!std::is_same<Volume, Voxel_runs_3>::value>>
Auto_skeleton_3_report auto_skeleton_3(Skeleton_3<K>& skeleton, const Volume& volume,
                                       const NamedParameters& np = parameters::default_values()) {
  return auto_skeleton_3(skeleton, Voxel_runs_3(volume), np);
}

} // namespace phasemesh

#endif // PHASEMESH_AUTO_SKELETON_3_H
