// phasemesh/auto_skeleton.h -- the automatic skeleton: the paper's "Automatic
// Mesh Generation" (Fig. 12), OOF2 2.3's OOF.Skeleton.Auto
// (doc/method.md sections 2.2 and 4).
//
//   auto_skeleton(mesh, runs, np) -> Auto_skeleton_report
//   auto_skeleton(mesh, image, np)   (any ImageSamplingTraits model)
//
// Replaces the content of `mesh` with a skeleton made by this sequence, each
// step with OOF2's parameters unless Auto_steps (named parameter auto_steps)
// says otherwise:
// 1. "grid": a quad grid of ceil(n0_x) x ceil(n0_y) elements, where
//    n0 = size / maxscale per axis, clamped below at 1, and size is the
//    domain's extent in the chosen units (pixels, physical units, or 1);
// 2. "refine": nrefine times Refine (phasemesh/refine.h) of the
//    heterogeneous elements (H < threshold), bisection with minlength 0,
//    rule set Quick, alpha 0.8; nrefine = ceil(max over the axes of
//    log2(n1 / n0)), n1 = size / minscale, with the un-rounded n0 (0 when
//    minscale = maxscale);
// 3. "snap refine": one Refine of the heterogeneous elements with the
//    transition-point divider, minlength 0.1 pixel, Quick, alpha 0.8;
// 4. "rationalize": Rationalize (phasemesh/rationalize.h) of all elements,
//    average energy with alpha 0.8, the three rationalizers with OOF2's
//    thresholds, 2 iterations;
// 5. "pin": pin_internal_boundary_nodes (phasemesh/pin_nodes.h);
// 6. "smooth": Smooth (phasemesh/smooth.h) of all nodes, average energy with
//    alpha 0.3, T 0, 5 fixed iterations;
// 7. "unpin": the nodes pinned in step 5 are unpinned; they keep their
//    positions.
// The result is deterministic for a given random_seed (rationalize and smooth
// shuffle their targets). On return the face maps f:homogeneity, f:category
// and f:shape_energy hold every element's measures (Smooth writes them; they
// are computed when Smooth is switched off), so the FE writers of
// phasemesh/io/fe_mesh.h can group the elements by category at once.
//
// Named parameters:
// - maxscale: double > 0, the largest element size, in `units`; default
//   60 S / 484 (the paper's 60 pixels on its 484 x 484 images, scaled to
//   S = sqrt(W H), the geometric mean of the image's sides in those units;
//   default_auto_scales);
// - minscale: double in (0, maxscale], the size at which refinement stops;
//   default 20 S / 484 (at least 1/16 pixel, at most maxscale); it must be at
//   least 1/16 of a pixel (finer refinement is refused rather than allowed
//   to exhaust memory);
// - threshold: double in (0, 1], the homogeneity below which an element is
//   refined; default 0.9;
// - units: Units::pixel (default), Units::physical or Units::fractional
//   (the domain is 1 x 1);
// - auto_steps: Auto_steps, the parameters of every step (default: OOF2's);
// - random_seed: unsigned int, default 0, passed to rationalize and smooth;
// - periodicity: Periodicity::none (default), x, y or xy: the grid is
//   periodic and every step keeps it so (phasemesh/periodicity.h);
// - visitor: a model of Auto_skeleton_visitor (default: none); it gets
//   step(Auto_step, mesh) after each step, with the number of elements, the
//   homogeneity index, the step's time and the skeleton so far, and each
//   modifier's
//   started/progress/finished calls (phasemesh/modifier_visitor.h). Each
//   step's homogeneity index is measured only when a visitor is given
//   (otherwise it is NaN in the step's report), and that measurement is not
//   counted in `seconds`;
// - report_homogeneity: bool, default true: the report's homogeneity_index
//   is the final skeleton's (one measurement of its elements after the last
//   step, not counted in `seconds`; free when a visitor measured the last
//   step); false leaves it NaN;
// - geom_traits.
//
// Throws Invalid_parameter, leaving `mesh` untouched, for a scale that is not
// finite and positive, minscale > maxscale, minscale below 1/16 pixel, a
// threshold outside (0, 1], or Auto_steps outside their ranges; Invalid_parameter
// from make_grid_skeleton if the grid would be too large. The mesh is built
// aside and moved into `mesh` at the end, so `mesh` is also untouched if a
// step (or the visitor) throws.
#ifndef PHASEMESH_AUTO_SKELETON_H
#define PHASEMESH_AUTO_SKELETON_H

#include <phasemesh/acceptance_criteria.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/concepts.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/node_targets.h>
#include <phasemesh/pin_nodes.h>
#include <phasemesh/rationalize.h>
#include <phasemesh/refine.h>
#include <phasemesh/skeleton_statistics.h>
#include <phasemesh/smooth.h>
#include <phasemesh/units.h>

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

/// The parameters of the steps of auto_skeleton; the defaults are OOF2 2.3's.
struct Auto_steps {
  // Refine (steps 2 and 3)
  Refinement_rule_set rule_set = Refinement_rule_set::quick;
  double refine_alpha = 0.8;
  double bisection_minlength = 0.0; ///< pixels
  bool snap_refine = true;
  double snap_minlength = 0.1; ///< pixels (OOF2's "arbitrary" tenth of a pixel)
  // Rationalize (step 4)
  bool rationalize = true;
  Acceptance_criterion rationalize_criterion = Acceptance_criterion::average_energy(0.8);
  Rationalizers rationalizers = two_iterations();
  // Pin, Smooth, Unpin (steps 5-7)
  bool pin_internal_boundary_nodes = true;
  bool smooth = true;
  Acceptance_criterion smooth_criterion = Acceptance_criterion::average_energy(0.3);
  Iteration_control smooth_iterations = Iteration_control::fixed(5);

  /// Throws Invalid_parameter for a parameter outside its range.
  void check() const {
    if (!(refine_alpha >= 0 && refine_alpha <= 1))
      throw Invalid_parameter("the refine alpha must be in [0, 1]");
    if (!(bisection_minlength >= 0) || !std::isfinite(bisection_minlength) || !(snap_minlength >= 0) ||
        !std::isfinite(snap_minlength))
      throw Invalid_parameter("the refine minlengths must be finite and >= 0");
    rationalize_criterion.check();
    rationalizers.check();
    smooth_criterion.check();
    smooth_iterations.check();
  }

private:
  static Rationalizers two_iterations() {
    Rationalizers r;
    r.iterations = 2;
    return r;
  }
};

/// What auto_skeleton reports after each step.
struct Auto_step {
  std::string name;              ///< "grid", "refine", "snap refine", "rationalize", "pin", "smooth", "unpin"
  std::size_t nodes = 0, elements = 0;
  double homogeneity_index = std::numeric_limits<double>::quiet_NaN(); ///< measured only for a visitor
  double seconds = 0;            ///< the step's time
};

/// The visitor of auto_skeleton: Modifier_visitor's calls, and
/// step(report, mesh) after each step, with the skeleton as it is then (the
/// mesh being built, not yet the caller's). Derive from it and hide what you
/// need.
struct Auto_skeleton_visitor : Modifier_visitor {
  template <class Mesh>
  void step(const Auto_step&, const Mesh&) {}
};

/// What auto_skeleton did.
struct Auto_skeleton_report {
  std::size_t x_elements = 0, y_elements = 0; ///< the initial grid
  std::size_t refinements = 0;                ///< nrefine
  std::vector<Auto_step> steps;
  double seconds = 0; ///< the sum of the steps' times
  /// The homogeneity index of the skeleton returned (NaN with
  /// report_homogeneity(false)); its measurement is not in `seconds`.
  double homogeneity_index = std::numeric_limits<double>::quiet_NaN();
};

/// The grid and the number of refinements auto_skeleton uses (section 2.2).
struct Auto_grid {
  std::size_t x_elements = 1, y_elements = 1, refinements = 0;
};

/// The size of the initial grid and nrefine for `domain`, scales in `units`.
/// Throws Invalid_parameter for scales that are not finite and positive,
/// minscale > maxscale or minscale below 1/16 pixel.
inline Auto_grid auto_grid(const Domain& domain, double maxscale, double minscale, Units units) {
  if (!(maxscale > 0) || !std::isfinite(maxscale) || !(minscale > 0) || !std::isfinite(minscale))
    throw Invalid_parameter("maxscale and minscale must be finite and > 0");
  if (minscale > maxscale) throw Invalid_parameter("minscale must not exceed maxscale");
  const Domain_extent e = extent_in(domain, units);
  const double sx = e.x, sy = e.y, pixel = e.pixel;
  if (minscale < pixel / 16)
    throw Invalid_parameter("minscale must be at least 1/16 of a pixel (" + std::to_string(pixel / 16) +
                            " in these units)");
  const double n0x = std::max(1.0, sx / maxscale), n0y = std::max(1.0, sy / maxscale);
  const double ratio = std::max(sx / minscale / n0x, sy / minscale / n0y);
  Auto_grid g;
  const double gx = std::ceil(n0x), gy = std::ceil(n0y);
  if (!(gx * gy <= double(max_grid_nodes)))
    throw Invalid_parameter("maxscale is too small: the grid would have more than " +
                            std::to_string(max_grid_nodes) + " nodes");
  g.x_elements = std::size_t(gx);
  g.y_elements = std::size_t(gy);
  // Guard against log2 of a ratio a hair above a power of two by round-off.
  const double levels = std::log2(ratio);
  const double nearest = std::round(levels);
  g.refinements = ratio <= 1 ? 0 : std::size_t(std::abs(levels - nearest) < 1e-12 ? nearest : std::ceil(levels));
  return g;
}

/// The default scales of auto_skeleton for `domain` in `units`: maxscale =
/// 60 S / 484 and minscale = 20 S / 484, S = sqrt(W H) the geometric mean of
/// the domain's sides in those units (the width W on a square image: the
/// paper's 60 and 20 pixels on its 484 x 484 images), minscale raised to 1/16
/// pixel on images smaller than 25 pixels. The mean rather than the width
/// alone, so that a long thin image does not get elements a fraction of its
/// long side's pixels wide (a 1 x 20,000 image would get 1.45 million).
inline std::pair<double, double> default_auto_scales(const Domain& domain, Units units) {
  const Domain_extent e = extent_in(domain, units);
  const double side = std::sqrt(e.x * e.y);
  const double maxscale = 60.0 * side / 484.0;
  return {maxscale, std::min(maxscale, std::max(20.0 * side / 484.0, e.pixel / 16))};
}

namespace internal {

/// Adds `step` to `report` (an Auto_skeleton_report or Auto_skeleton_3_report)
/// and tells the visitor.
template <class Visitor, class Report, class Mesh>
void report_step(Visitor& visitor, Report& report, Auto_step step, const Mesh& mesh) {
  report.seconds += step.seconds;
  report.steps.push_back(step);
  unwrap_visitor(visitor).step(report.steps.back(), mesh);
}

} // namespace internal

namespace internal {

template <class Mesh, class NamedParameters>
Auto_skeleton_report auto_skeleton_worker(Mesh& mesh, const Category_runs& runs,
                                   const NamedParameters& np) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Clock = std::chrono::steady_clock;
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  namespace pnp = phasemesh::parameters;

  const Domain& domain = runs.domain();
  const Units units = choose_parameter(get_parameter(np, internal_np::units), Units::pixel);
  const std::pair<double, double> defaults = default_auto_scales(domain, units);
  const double maxscale = choose_parameter(get_parameter(np, internal_np::maxscale), defaults.first);
  const double minscale = choose_parameter(get_parameter(np, internal_np::minscale), std::min(maxscale, defaults.second));
  const double threshold = choose_parameter(get_parameter(np, internal_np::threshold), 0.9);
  const Auto_steps steps = choose_parameter(get_parameter(np, internal_np::auto_steps), Auto_steps());
  const unsigned int seed = static_cast<unsigned int>(choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u));
  const Kernel gt = choose_parameter<Kernel>(get_parameter(np, CGAL::internal_np::geom_traits));
  constexpr bool measure =
      !parameters::is_default_parameter<NamedParameters, CGAL::internal_np::visitor_t>::value;
  const bool report_index = choose_parameter(get_parameter(np, internal_np::report_homogeneity), true);
  auto visitor = choose_parameter(get_parameter(np, CGAL::internal_np::visitor), Auto_skeleton_visitor());

  if (!(threshold > 0 && threshold <= 1)) throw Invalid_parameter("the threshold must be in (0, 1]");
  steps.check();
  const Auto_grid grid = auto_grid(domain, maxscale, minscale, units);

  Auto_skeleton_report report;
  report.x_elements = grid.x_elements;
  report.y_elements = grid.y_elements;
  report.refinements = grid.refinements;

  Mesh work;
  auto start = Clock::now();
  auto finish = [&](const char* name) {
    Auto_step step;
    step.name = name;
    step.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    step.nodes = work.number_of_vertices();
    step.elements = work.number_of_faces();
    if constexpr (measure) step.homogeneity_index = skeleton_statistics(work, runs).homogeneity_index;
    internal::report_step(visitor, report, step, work);
    start = Clock::now();
  };
  auto modifier_visitor = std::ref(internal::unwrap_visitor(visitor));

  const Periodicity periodic = choose_parameter(get_parameter(np, internal_np::periodicity), Periodicity::none);
  make_grid_skeleton(work, domain, grid.x_elements, grid.y_elements, pnp::geom_traits(gt).periodicity(periodic));
  finish("grid");
  bool measures_stored = false; // f:homogeneity and f:category true for every element

  const Refinement_targets targets = Refinement_targets::heterogeneous_elements(threshold);
  internal::Refine_handover handover; // each refinement's measures, for the next
  auto refinement = [&](Refinement_divider divider, double minlength, const char* name) {
    internal::refine_skeleton(work, runs,
                              pnp::refinement_targets(targets)
                                  .divider(divider)
                                  .minlength(minlength)
                                  .rule_set(steps.rule_set)
                                  .alpha(steps.refine_alpha)
                                  .geom_traits(gt)
                                  .visitor(modifier_visitor),
                              &handover);
    measures_stored = true;
    finish(name);
  };
  for (std::size_t k = 0; k < grid.refinements; ++k)
    refinement(Refinement_divider::bisection, steps.bisection_minlength, "refine");
  if (steps.snap_refine) refinement(Refinement_divider::transition_points, steps.snap_minlength, "snap refine");
  if (steps.rationalize) {
    // `work` is built aside, so the steps need no strong guarantee of their own.
    internal::rationalize_elements(work, runs,
                                   pnp::acceptance_criterion(steps.rationalize_criterion)
                                       .rationalizers(steps.rationalizers)
                                       .random_seed(seed)
                                       .geom_traits(gt)
                                       .visitor(modifier_visitor),
                                   measures_stored);
    measures_stored = true;
    finish("rationalize");
  }
  std::vector<typename Mesh::Vertex_index> pinned_here;
  if (steps.pin_internal_boundary_nodes) {
    auto pinned = pinned_map(work);
    std::vector<bool> before;
    for (auto v : work.vertices()) before.push_back(get(pinned, v));
    if (measures_stored) {
      // Refine and Rationalize have just written every element's category.
      const auto c_map = category_map(work);
      std::vector<int> category(work.num_faces() + work.number_of_removed_faces(), -1);
      for (auto f : work.faces()) category[std::size_t(f)] = get(c_map, f);
      internal::pin_between_categories(work, category);
    } else {
      pin_internal_boundary_nodes(work, runs);
    }
    std::size_t k = 0;
    for (auto v : work.vertices()) {
      const bool was_pinned = before[k++];
      if (get(pinned, v) && !was_pinned) pinned_here.push_back(v);
    }
    finish("pin");
  }
  if (steps.smooth) {
    internal::smooth_nodes(work, runs,
                           pnp::node_targets(Node_targets::all_nodes())
                               .acceptance_criterion(steps.smooth_criterion)
                               .iteration_control(steps.smooth_iterations)
                               .random_seed(seed)
                               .geom_traits(gt)
                               .visitor(modifier_visitor),
                           measures_stored);
    finish("smooth");
  }
  if (steps.pin_internal_boundary_nodes) {
    auto pinned = pinned_map(work);
    for (auto v : pinned_here) put(pinned, v, false);
    finish("unpin");
  }
  if (!steps.smooth) {
    const std::vector<Element_measure> measures = measure_elements(work, runs, pnp::geom_traits(gt));
    assign_element_measures(work, measures);
    if (report_index) report.homogeneity_index = statistics_of(work, measures, domain).homogeneity_index;
  } else if (report_index) {
    report.homogeneity_index = measure && !report.steps.empty()
                                   ? report.steps.back().homogeneity_index
                                   : skeleton_statistics(work, runs, pnp::geom_traits(gt)).homogeneity_index;
  }
  mesh = std::move(work);
  return report;
}

} // namespace internal

namespace internal {
/// The named parameters auto_skeleton reads (doc/named_parameters.md).
struct Auto_skeleton_reads : Reads<internal_np::auto_steps_t, internal_np::maxscale_t, internal_np::minscale_t,
            internal_np::threshold_t, internal_np::units_t, internal_np::periodicity_t,
            internal_np::report_homogeneity_t, CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Auto_skeleton_report auto_skeleton(Mesh& mesh, const Category_runs& runs,
                                   const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Auto_skeleton_reads>(np);
  if constexpr (check_skeleton_mesh<Mesh>()) return internal::auto_skeleton_worker(mesh, runs, np);
  else return Auto_skeleton_report();
}

/// auto_skeleton over an image: the same, with Category_runs(image).
template <class Mesh, class ImageSamplingTraits, class NamedParameters = parameters::Default_named_parameters,
          class = std::enable_if_t<!std::is_same<ImageSamplingTraits, Category_runs>::value>>
Auto_skeleton_report auto_skeleton(Mesh& mesh, const ImageSamplingTraits& image,
                                   const NamedParameters& np = parameters::default_values()) {
  if constexpr (check_skeleton_mesh<Mesh>()) return auto_skeleton(mesh, Category_runs(image), np);
  else return Auto_skeleton_report();
}

} // namespace phasemesh

#endif // PHASEMESH_AUTO_SKELETON_H
