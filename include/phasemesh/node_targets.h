// phasemesh/node_targets.h -- which nodes a node mover tries to move
// (OOF2's FiddleNodesTargets and Snap Nodes targets, doc/method.md
// section 3.1), and iteration control for Anneal and Smooth (section 3.2).
//
// Pinned nodes and corners (nodes that cannot move in x or y) are never
// targets. Heterogeneous Elements is recomputed before every iteration; the
// other targets are computed once.
#ifndef PHASEMESH_NODE_TARGETS_H
#define PHASEMESH_NODE_TARGETS_H

#include <phasemesh/exceptions.h>

#include <cmath>
#include <cstddef>
#include <sstream>
#include <vector>

namespace phasemesh {

/// The nodes a node mover works on.
struct Node_targets {
  enum class Kind { all_nodes, selected_nodes, non_boundary_nodes, selected_elements, heterogeneous_elements };
  Kind kind = Kind::all_nodes;
  double threshold = 0.9;            ///< heterogeneous elements: H < threshold
  std::vector<std::size_t> selected; ///< node indices, or element indices

  static Node_targets all_nodes() { return {}; }
  static Node_targets selected_nodes(std::vector<std::size_t> nodes) {
    return {Kind::selected_nodes, 0.9, std::move(nodes)};
  }
  /// Nodes whose elements all have the same dominant category.
  static Node_targets non_boundary_nodes() { return {Kind::non_boundary_nodes, 0.9, {}}; }
  /// The nodes of the given elements.
  static Node_targets selected_elements(std::vector<std::size_t> elements) {
    return {Kind::selected_elements, 0.9, std::move(elements)};
  }
  /// The nodes of elements with H < threshold (recomputed every iteration).
  static Node_targets heterogeneous_elements(double threshold = 0.9) {
    return {Kind::heterogeneous_elements, threshold, {}};
  }

  /// Throws Invalid_parameter for a homogeneity threshold outside (0, 1].
  void check() const {
    if (kind == Kind::heterogeneous_elements && !(threshold > 0 && threshold <= 1))
      throw Invalid_parameter("the homogeneity threshold of the node targets must be in (0, 1]");
  }
};

/// How many iterations Anneal and Smooth run.
struct Iteration_control {
  enum class Kind { fixed, conditional };
  /// Conditional: what an iteration must reach to succeed.
  enum class Condition { acceptance_rate, energy_reduction_rate, both, either };
  Kind kind = Kind::fixed;
  std::size_t iterations = 5;           ///< fixed: number of iterations (OOF2: 5)
  Condition condition = Condition::acceptance_rate;
  double acceptance_rate_percent = 7;   ///< OOF2's default 7 %
  double reduction_rate_percent = 0.1;  ///< OOF2's default 0.1 %
  std::size_t extra = 0;                ///< consecutive failed iterations allowed
  std::size_t maximum = 100;            ///< at most this many iterations

  static Iteration_control fixed(std::size_t n = 5) {
    Iteration_control c;
    c.iterations = n;
    return c;
  }
  static Iteration_control conditional(Condition condition = Condition::acceptance_rate, std::size_t extra = 0,
                                       std::size_t maximum = 100, double acceptance_rate_percent = 7,
                                       double reduction_rate_percent = 0.1) {
    Iteration_control c;
    c.kind = Kind::conditional;
    c.condition = condition;
    c.extra = extra;
    c.maximum = maximum;
    c.acceptance_rate_percent = acceptance_rate_percent;
    c.reduction_rate_percent = reduction_rate_percent;
    return c;
  }

  /// The cap on iterations in every mode.
  std::size_t cap() const { return kind == Kind::fixed ? iterations : maximum; }

  /// Throws Invalid_parameter for a cap above 100000 or a non-finite rate.
  void check() const {
    if (cap() > 100000 || !std::isfinite(acceptance_rate_percent) || !std::isfinite(reduction_rate_percent)) {
      std::ostringstream s;
      s << "iteration control out of range: at most 100000 iterations and finite rates";
      throw Invalid_parameter(s.str());
    }
  }

  /// Whether an iteration with these rates succeeds (conditional mode).
  bool succeeds(double acceptance_percent, double reduction_percent) const {
    const bool a = acceptance_percent >= acceptance_rate_percent;
    const bool r = reduction_percent >= reduction_rate_percent;
    switch (condition) {
    case Condition::acceptance_rate: return a;
    case Condition::energy_reduction_rate: return r;
    case Condition::both: return a && r;
    case Condition::either: return a || r;
    }
    return a;
  }
};

/// What a node mover did.
struct Node_move_report {
  std::size_t iterations = 0;
  std::size_t moves_tried = 0;
  std::size_t accepted = 0;
  std::size_t rejected_illegal = 0; ///< trial changes that made an element illegal
  std::size_t rejected = 0;         ///< legal trial changes the criterion refused
  double energy_before = 0;         ///< sum of element energies before
  double energy_after = 0;          ///< and after
};

} // namespace phasemesh

#endif // PHASEMESH_NODE_TARGETS_H
