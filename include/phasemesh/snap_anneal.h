// phasemesh/snap_anneal.h -- Snap Anneal: Anneal whose trial positions are
// transition points (OOF2 2.1's SnapAnneal, doc/method.md section
// 3.6; removed from OOF2 2.3 as mostly redundant with Snap Nodes).
//
//   snap_anneal(mesh, runs, np) -> Node_move_report
//
// Each iteration shuffles the target nodes; a node's trial changes are one per
// segment at it: the move to the transition point on that segment nearest the
// node, if the move keeps its fixed coordinates. The acceptance criterion
// picks the best (or none). Like OOF2 2.1, the temperature is accepted and
// not used. Named parameters: node_targets, acceptance_criterion, alpha,
// iteration_control (fixed 5), random_seed, visitor, geom_traits.
#ifndef PHASEMESH_SNAP_ANNEAL_H
#define PHASEMESH_SNAP_ANNEAL_H

#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/rollback.h>
#include <phasemesh/snap_nodes.h>

namespace phasemesh {

namespace internal {
/// The named parameters snap_anneal reads (doc/named_parameters.md).
struct Snap_anneal_reads : Reads<internal_np::node_targets_t, internal_np::acceptance_criterion_t, internal_np::alpha_t,
            CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t, internal_np::iteration_control_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Node_move_report snap_anneal(Mesh& mesh, const Category_runs& runs,
                             const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Snap_anneal_reads>(np);
  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  return internal::run_node_mover("snap_anneal", mesh, runs, np, false, [](auto& mover, internal::Random&, const auto&) {
    return [&mover](auto v) {
      std::vector<typename std::decay_t<decltype(mover)>::Moves> trials;
      for (const auto& c : internal::snap_candidates(mover, v)) trials.push_back({{v, c}});
      return trials;
    };
  });
}

} // namespace phasemesh

#endif // PHASEMESH_SNAP_ANNEAL_H
