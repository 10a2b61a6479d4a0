// phasemesh/anneal.h -- Anneal: random node moves kept when the energy drops
// (OOF2's Anneal, doc/method.md section 3.3; the paper's Table I).
//
//   anneal(mesh, runs, np) -> Node_move_report
//
// Each iteration shuffles the target nodes; each node tries one move by a
// Gaussian step of width delta pixels in x and in y (independently), with its
// fixed coordinates kept (edge nodes slide along their side). The acceptance
// criterion decides on deltaE = mean E after - mean E before over the node's
// elements; a move it refuses is still taken, when the temperature T > 0 and
// the move is legal, with probability exp(-deltaE / T). An illegal move is
// never taken. Iterations: a fixed number (default 5) or conditional on the
// acceptance and energy-reduction rates, never more than the cap.
//
// Named parameters: node_targets (Node_targets::all_nodes()),
// acceptance_criterion (Acceptance_criterion::average_energy(0.3)), alpha
// (the criterion's alpha, when given), temperature (0), delta (1.0 pixel; at most anneal_max_delta: the image's
// larger side in pixels, or 1000), iteration_control
// (Iteration_control::fixed(5)), random_seed (0: the same seed gives the same
// mesh), visitor (a Modifier_visitor), geom_traits. Writes f:homogeneity, f:category and f:shape_energy.
// Throws Invalid_parameter (the mesh untouched) for parameters out of range.
#ifndef PHASEMESH_ANNEAL_H
#define PHASEMESH_ANNEAL_H

#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/rollback.h>
#include <phasemesh/internal/node_mover.h>

namespace phasemesh {

/// The widest Gaussian step anneal takes, in pixels: the image's larger side,
/// or 1000 on an image smaller than that.
inline double anneal_max_delta(const Domain& domain) {
  return std::max(1000.0, double(std::max(domain.pixels_x, domain.pixels_y)));
}

namespace internal {
/// The named parameters anneal reads (doc/named_parameters.md).
struct Anneal_reads : Reads<internal_np::node_targets_t, internal_np::acceptance_criterion_t, internal_np::alpha_t,
            CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t, internal_np::iteration_control_t,
            internal_np::temperature_t, internal_np::delta_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Node_move_report anneal(Mesh& mesh, const Category_runs& runs,
                        const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Anneal_reads>(np);
  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  using FT = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::FT;
  return internal::run_node_mover("anneal", mesh, runs, np, true, [&](auto& mover, internal::Random& random, const auto& p) {
    if (!(p.delta > 0) || !std::isfinite(p.delta)) throw Invalid_parameter("delta must be a finite number > 0 (pixels)");
    const double limit = anneal_max_delta(runs.domain());
    if (p.delta > limit)
      throw Invalid_parameter("delta must be at most " + std::to_string(std::llround(limit)) +
                              " pixels here (the image's larger side, or 1000 on a smaller image): a wider "
                              "step only leaves the image, at a cost that grows with the step");
    const double dx = p.delta * runs.domain().pixel_width(), dy = p.delta * runs.domain().pixel_height();
    return [&mover, &random, &mesh, dx, dy](auto v) {
      using Moves = typename std::decay_t<decltype(mover)>::Moves;
      // Summed on the exact values (the ones clamp() would flatten lazy
      // sums to; the coordinates themselves otherwise).
      using ET = internal::Exact_value_type<FT>;
      const auto& e = internal::exact_point(mesh.point(v));
      const ET x = e.x() + ET(dx * random.normal());
      const ET y = e.y() + ET(dy * random.normal());
      return std::vector<Moves>{{{v, mover.clamp_exact(v, x, y)}}};
    };
  });
}

} // namespace phasemesh

#endif // PHASEMESH_ANNEAL_H
