// phasemesh/refine.h -- Refine: split elements along marked segments, exactly
// as OOF2 does (doc/method.md sections 3.1, 3.7, 3.8;
// doc/method.md section 3.7.1; the paper's "Refine" and "Snap Refine").
//
//   refine(mesh, runs, np) -> Refine_report
//
// 1. Mark. The targets (Refinement_targets) are visited in mesh order; each
//    target element has all its segments marked, edge k running from its
//    node k to node k + 1. The divider puts fractions on a segment:
//    - bisection: {1/2} if the segment is at least 2 minlength pixels long;
//    - trisection: {1/3, 2/3} if it is at least 3 minlength pixels long;
//    - transition points (the paper's Snap Refine): where the segment changes
//      category (phasemesh/transition_points.h, with minlength in pixels);
//      the fractions found from the two elements of a segment are merged
//      (pairs closer than minlength / length are averaged) and then reduced
//      to at most two (the most even split).
//    Marks belong to segments, so a neighbour that is not a target sees them
//    and the result stays conforming.
// 2. Signature. Each element counts the marks on its edges; the element is
//    rotated to the start that reads largest in base 32 (the first wins).
// 3. Rule. The rule for the signature (rule set Quick, OOF2's default, or
//    Large) subdivides the element; where a rule offers candidates, the one
//    with the lowest energy alpha (1 - sum A H / sum A) + (1 - alpha)
//    mean(shape energy) among the legal ones wins, and a later one must be
//    lower by more than 1e-10. If no candidate of an element is legal (a
//    very thin element whose new nodes round off its sides), the element's
//    segments lose their marks and the subdivision is made again without
//    them, so that Refine never makes an illegal element. Most Large rules also try every way of
//    splitting their quads into two triangles (OOF2's theVeryBest). The
//    tables are OOF2's (phasemesh/internal/refine/rule_tables.h). New nodes on a segment are made once and shared; a node on
//    a side of the domain keeps the side's coordinate exactly.
// There is no randomness: the result is determined by the skeleton.
//
// Named parameters:
// - refinement_targets: Refinement_targets, default
//   Refinement_targets::heterogeneous_elements(0.9);
// - divider: Refinement_divider::bisection (default), trisection or
//   transition_points;
// - minlength: double, in pixels, default 2.0 (OOF2's); 0 marks every segment;
// - rule_set: Refinement_rule_set::quick (default) or large;
// - alpha: double in [0, 1], default 0.3 (OOF2's GUI default);
// - visitor: a Modifier_visitor (default: none);
// - geom_traits.
// Throws Invalid_parameter (the mesh untouched) for alpha outside [0, 1], a
// negative or non-finite minlength, a homogeneity threshold outside (0, 1]
// or an aspect-ratio threshold below 1, a selected element that
// does not exist, or a mesh whose domain differs from the image's;
// Invalid_skeleton if a face is not a triangle or quad.
#ifndef PHASEMESH_REFINE_H
#define PHASEMESH_REFINE_H

#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/rollback.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/refine/refine_worker.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/named_function_parameters.h>

namespace phasemesh {

namespace internal {

/// Refine without the strong guarantee; `handover`, if given, carries the
/// element measures from one call to the next on the same skeleton
/// (Refine_handover; auto_skeleton's refinement steps).
template <class Mesh, class NamedParameters>
Refine_report refine_skeleton(Mesh& mesh, const Category_runs& runs, const NamedParameters& np,
                              Refine_handover* handover) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Point = typename Mesh::Point;
  using Kernel = typename CGAL::Kernel_traits<Point>::Kernel;
  const Refinement_targets targets =
      choose_parameter(get_parameter(np, internal_np::refinement_targets),
                       Refinement_targets::heterogeneous_elements());
  const Refinement_divider divider =
      choose_parameter(get_parameter(np, internal_np::divider), Refinement_divider::bisection);
  const double minlength = choose_parameter(get_parameter(np, internal_np::minlength), 2.0);
  const Refinement_rule_set rules =
      choose_parameter(get_parameter(np, internal_np::rule_set), Refinement_rule_set::quick);
  const double alpha = choose_parameter(get_parameter(np, internal_np::alpha), 0.3);
  const Kernel gt = choose_parameter<Kernel>(get_parameter(np, CGAL::internal_np::geom_traits));
  Refine_worker<Mesh, Kernel> worker(mesh, runs, gt, targets, divider, minlength, rules, alpha);
  worker.hand_over(handover);
  auto visitor = visitor_of(np);
  unwrap_visitor(visitor).started("refine");
  const Refine_report report = worker.run();
  unwrap_visitor(visitor).progress("refine", 1, 1);
  unwrap_visitor(visitor).finished("refine");
  return report;
}

} // namespace internal

namespace internal {
/// The named parameters refine reads (doc/named_parameters.md).
struct Refine_reads : Reads<internal_np::refinement_targets_t, internal_np::minlength_t, internal_np::rule_set_t,
            internal_np::alpha_t, CGAL::internal_np::visitor_t, internal_np::divider_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Refine_report refine(Mesh& mesh, const Category_runs& runs,
                     const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Refine_reads>(np);
  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  return internal::refine_skeleton(mesh, runs, np, nullptr);
}

namespace internal {
/// The named parameters snap_refine reads (doc/named_parameters.md).
struct Snap_refine_reads : Reads<internal_np::refinement_targets_t, internal_np::minlength_t, internal_np::rule_set_t,
            internal_np::alpha_t, CGAL::internal_np::visitor_t> {};
} // namespace internal

/// The paper's Snap Refine: refine(mesh, runs, np) with the transition-point
/// divider (OOF2 2.3 has no separate modifier). Same named parameters but
/// divider; minlength defaults to 2.0 pixels (OOF2's Auto uses 0.1).
template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Refine_report snap_refine(Mesh& mesh, const Category_runs& runs,
                          const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Snap_refine_reads>(np);
  return refine(mesh, runs, np.divider(Refinement_divider::transition_points));
}

} // namespace phasemesh

#endif // PHASEMESH_REFINE_H
