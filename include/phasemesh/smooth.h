// phasemesh/smooth.h -- Smooth: move each node to the average of its segment
// neighbours when the energy drops (OOF2's Smooth, reference/oof2-method.md
// section 3.4; the paper's Table I).
//
//   smooth(mesh, runs, np) -> Node_move_report
//
// Like Anneal (phasemesh/anneal.h), but the trial position is the plain
// average of the nodes that share a segment with the node (not a quad's
// diagonal node), with the node's fixed coordinates kept. Same named
// parameters, without delta; OOF2's Auto smooths with alpha 0.3.
#ifndef PHASEMESH_SMOOTH_H
#define PHASEMESH_SMOOTH_H

#include <phasemesh/internal/node_mover.h>

namespace phasemesh {

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Node_move_report smooth(Mesh& mesh, const Category_runs& runs,
                        const NamedParameters& np = parameters::default_values()) {
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  const Kernel gt = parameters::choose_parameter<Kernel>(parameters::get_parameter(np, CGAL::internal_np::geom_traits));
  const internal::Node_mover_parameters p = internal::node_mover_parameters(np);
  internal::Node_mover<Mesh, Kernel> mover(mesh, runs, gt, p.criterion);
  internal::Random random(p.seed);
  return internal::fiddle_nodes("smooth", internal::visitor_of(np), mover, p.targets, p.control, p.temperature, random, [&](auto v) {
    return std::vector<typename decltype(mover)::Moves>{{{v, mover.neighbour_average(v)}}};
  });
}

} // namespace phasemesh

#endif // PHASEMESH_SMOOTH_H
