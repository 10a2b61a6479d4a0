// phasemesh/smooth_3.h -- Smooth and Surface Smooth on a 3D skeleton (OOF3D's
// Smooth and SurfaceSmooth, doc/method_3.md section 8).
//
//   smooth_3(skeleton, runs, np) -> Node_move_report
//   surface_smooth_3(skeleton, runs, np) -> Node_move_report
//
// Both run anneal_3's driver (anneal_3.h): target nodes shuffled every
// iteration, one trial position each, kept by the same rule.
// - smooth_3: the trial position is the mean of the node's neighbours (the
//   nodes a segment joins it to) that are fixed in every coordinate it is
//   fixed in (OOF3D's averageConstrainedNbrPosition; a node on a face of the
//   box averages its neighbours on that face). Named parameters:
//   node_targets (all nodes), alpha (0.3), temperature (0),
//   iteration_control (fixed(5)), float_positions (false; anneal_3.h),
//   random_seed (17), visitor.
// - surface_smooth_3: the targets are the internal boundary nodes (nodes
//   whose elements have at least two known dominant categories, found again
//   before every iteration); the trial position is y + gamma (z - y), y the
//   node's position and z the constrained mean of its neighbours across a
//   segment whose elements have at least two known dominant categories (no
//   such neighbour: no move). Named parameters: gamma (0.1, in (0, 1]),
//   alpha (0.3), temperature (0), iteration_control (fixed(5)),
//   float_positions (false), random_seed (17), visitor. Unlike OOF3D,
//   pinned nodes are not targets (OOF3D's internal boundary nodes include
//   them, and would move them).
// Both write every element's homogeneity, category and shape energy, and
// throw Invalid_parameter as anneal_3 does, leaving the skeleton untouched.
#ifndef PHASEMESH_SMOOTH_3_H
#define PHASEMESH_SMOOTH_3_H

#include <phasemesh/internal/node_mover_3.h>

#include <cmath>

namespace phasemesh {

namespace internal {
struct Surface_smooth_3_reads : Reads<internal_np::alpha_t, internal_np::temperature_t,
                                      internal_np::iteration_control_t, internal_np::float_positions_t,
                                      CGAL::internal_np::random_seed_t,
                                      CGAL::internal_np::visitor_t, internal_np::gamma_t> {};
} // namespace internal

/// Smooths `skeleton` (see the file comment).
template <class K, class NamedParameters = parameters::Default_named_parameters>
Node_move_report smooth_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                          const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Node_mover_3_reads>(np);
  using Mover = internal::Node_mover_3<K>;
  return internal::run_node_mover_3("smooth_3", skeleton, runs, np, false,
                                    [](const Mover& mover, std::uint32_t n, internal::Oof_deviates&) {
                                      return mover.constrained_average(n, mover.neighbours(n));
                                    });
}

/// Smooths the internal boundaries of `skeleton` (see the file comment).
template <class K, class NamedParameters = parameters::Default_named_parameters>
Node_move_report surface_smooth_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                                  const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Surface_smooth_3_reads>(np);
  const double gamma = parameters::choose_parameter(parameters::get_parameter(np, internal_np::gamma), 0.1);
  if (!(gamma > 0 && gamma <= 1)) throw Invalid_parameter("gamma must be in (0, 1]");
  using Mover = internal::Node_mover_3<K>;
  return internal::run_node_mover_3("surface_smooth_3", skeleton, runs, np, true,
                                    [gamma](const Mover& mover, std::uint32_t n, internal::Oof_deviates&) {
                                      using FT = typename K::FT;
                                      const auto& y = mover.skeleton().point(n);
                                      const auto z = mover.constrained_average(n, mover.neighbours(n, true));
                                      const FT g(gamma);
                                      return typename K::Point_3(y.x() + g * (z.x() - y.x()), y.y() + g * (z.y() - y.y()),
                                                                 y.z() + g * (z.z() - y.z()));
                                    });
}

} // namespace phasemesh

#endif // PHASEMESH_SMOOTH_3_H
