// phasemesh/smooth.h -- Smooth: move each node to the average of its segment
// neighbours when the energy drops (OOF2's Smooth, doc/method.md
// section 3.4; the paper's Table I).
//
//   smooth(mesh, runs, np) -> Node_move_report
//
// Like Anneal (phasemesh/anneal.h), but the trial position is the plain
// average of the nodes that share a segment with the node (not a quad's
// diagonal node), with the node's fixed coordinates kept. Same named
// parameters as anneal (node_targets, acceptance_criterion, alpha,
// temperature, iteration_control, random_seed, visitor, geom_traits), without
// delta; OOF2's Auto smooths with alpha 0.3.
#ifndef PHASEMESH_SMOOTH_H
#define PHASEMESH_SMOOTH_H

#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/rollback.h>
#include <phasemesh/internal/node_mover.h>

namespace phasemesh {

namespace internal {

/// Smooth without the strong guarantee; `stored_homogeneity_current` as in
/// Node_mover::adopt_stored_homogeneity.
template <class Mesh, class NamedParameters>
Node_move_report smooth_nodes(Mesh& mesh, const Category_runs& runs, const NamedParameters& np,
                              bool stored_homogeneity_current) {
  return run_node_mover("smooth", mesh, runs, np, true, [](auto& mover, Random&, const auto&) {
    return [&mover](auto v) {
      return std::vector<typename std::decay_t<decltype(mover)>::Moves>{{{v, mover.neighbour_average(v)}}};
    };
  }, stored_homogeneity_current, true);
}

} // namespace internal

namespace internal {
/// The named parameters smooth reads (doc/named_parameters.md).
struct Smooth_reads : Reads<internal_np::node_targets_t, internal_np::acceptance_criterion_t, internal_np::alpha_t,
            CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t, internal_np::iteration_control_t,
            internal_np::temperature_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Node_move_report smooth(Mesh& mesh, const Category_runs& runs,
                        const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Smooth_reads>(np);
  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  return internal::smooth_nodes(mesh, runs, np, false);
}

} // namespace phasemesh

#endif // PHASEMESH_SMOOTH_H
