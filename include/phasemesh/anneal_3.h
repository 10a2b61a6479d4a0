// phasemesh/anneal_3.h -- Anneal on a 3D skeleton: random node moves kept when
// the energy drops (OOF3D's Anneal, doc/method_3.md section 8).
//
//   anneal_3(skeleton, runs, np) -> Node_move_report
//
// Each iteration shuffles the target nodes (OOF3D's generator and shuffle);
// each node tries one move by a Gaussian step of delta voxels along each axis
// (x + delta (dx g1, dy g2, dz g3), dx, dy, dz the voxel's edges, g OOF3D's
// gasdev deviates), its fixed coordinates kept (nodes on a face of the box
// slide in it, on an edge along it; corners never move). The move is kept
// when it is legal, makes no more suspect elements, and the mean effective
// energy of the node's elements does not rise; a legal move that raises it
// is still kept, when the temperature T > 0, with probability
// exp(-deltaE / T). Pinned nodes never move.
//
// Named parameters: node_targets (Node_targets_3::all_nodes()), alpha (0.3),
// temperature (0), delta (1.0 voxel; at most the volume's largest side in
// voxels, or 1000), iteration_control (Iteration_control::fixed(5)),
// float_positions (false; true rounds every trial position to the nearest
// float, as OOF3D's VTK points do: with seed 17, OOF3D's Anneal references
// come out node for node), random_seed (17, OOF3D's default: the same seed
// gives the same skeleton),
// visitor (a Modifier_visitor: started, progress after each iteration,
// finished). Writes every element's homogeneity, category and shape energy.
// Throws Invalid_parameter for parameters out of range, a group the skeleton
// does not have, or a volume whose physical size is not the skeleton's box,
// leaving the skeleton untouched (the strong guarantee: the work is done on a
// copy swapped in at the end).
#ifndef PHASEMESH_ANNEAL_3_H
#define PHASEMESH_ANNEAL_3_H

#include <phasemesh/internal/node_mover_3.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace phasemesh {

namespace internal {
struct Anneal_3_reads : Reads<internal_np::node_targets_t, internal_np::alpha_t, internal_np::temperature_t,
                              internal_np::iteration_control_t, internal_np::float_positions_t,
                              CGAL::internal_np::random_seed_t,
                              CGAL::internal_np::visitor_t, internal_np::delta_t> {};
} // namespace internal

/// Anneals `skeleton` (see the file comment).
template <class K, class NamedParameters = parameters::Default_named_parameters>
Node_move_report anneal_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                          const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Anneal_3_reads>(np);
  const double delta = parameters::choose_parameter(parameters::get_parameter(np, internal_np::delta), 1.0);
  const double limit = std::max(1000.0, double(std::max({runs.width(), runs.height(), runs.depth()})));
  if (!(delta > 0) || !(delta <= limit))
    throw Invalid_parameter("delta must be a number > 0 and at most " + std::to_string(std::llround(limit)) +
                            " voxels (the volume's largest side, or 1000)");
  using Mover = internal::Node_mover_3<K>;
  return internal::run_node_mover_3("anneal_3", skeleton, runs, np, false,
                                    [delta](const Mover& mover, std::uint32_t n, internal::Oof_deviates& random) {
                                      using FT = typename K::FT;
                                      const auto voxel = mover.voxel();
                                      const auto& p = mover.skeleton().point(n);
                                      const double gx = random.normal(), gy = random.normal(), gz = random.normal();
                                      return typename K::Point_3(p.x() + FT(delta * voxel[0] * gx),
                                                                 p.y() + FT(delta * voxel[1] * gy),
                                                                 p.z() + FT(delta * voxel[2] * gz));
                                    });
}

} // namespace phasemesh

#endif // PHASEMESH_ANNEAL_3_H
