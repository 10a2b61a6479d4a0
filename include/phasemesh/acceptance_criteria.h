// phasemesh/acceptance_criteria.h -- OOF2's acceptance criteria for trial
// changes (doc/method.md section 1.7), shared by every modifier
// that proposes changes: the node movers and the topology modifiers.
//
// A change replaces some elements by others (or moves nodes, which replaces
// the elements around them by moved copies). Its energy difference is
//   deltaE = mean E over the elements after - mean E over the elements before
// (unweighted means; E the effective energy with the criterion's alpha).
// Among the legal changes of one decision:
// - Average Energy: the one with the most negative deltaE, if deltaE < 0
//   (strict; ties keep the first);
// - Unconditional: the one with the smallest deltaE, even if positive;
// - Limited Average Energy / Limited Unconditional: the same, over the changes
//   whose every element after meets H >= homogeneity and E_shape <= shape,
//   unless it existed before and did not get worse.
// An illegal change is never accepted.
#ifndef PHASEMESH_ACCEPTANCE_CRITERIA_H
#define PHASEMESH_ACCEPTANCE_CRITERIA_H

#include <phasemesh/exceptions.h>

#include <cmath>
#include <cstddef>
#include <optional>
#include <sstream>
#include <vector>

namespace phasemesh {

/// How a modifier decides which trial change to keep.
struct Acceptance_criterion {
  enum class Kind { average_energy, unconditional, limited_average_energy, limited_unconditional };
  Kind kind = Kind::average_energy;
  double alpha = 0.3;               ///< weight of homogeneity in E (OOF2's default 0.3)
  double homogeneity_limit = 0.9;   ///< Limited criteria: least H of an element after
  double shape_energy_limit = 0.4;  ///< Limited criteria: largest E_shape of an element after

  static Acceptance_criterion average_energy(double alpha = 0.3) { return {Kind::average_energy, alpha}; }
  static Acceptance_criterion unconditional(double alpha = 0.3) { return {Kind::unconditional, alpha}; }
  static Acceptance_criterion limited_average_energy(double alpha = 0.3, double homogeneity = 0.9,
                                                     double shape_energy = 0.4) {
    return {Kind::limited_average_energy, alpha, homogeneity, shape_energy};
  }
  static Acceptance_criterion limited_unconditional(double alpha = 0.3, double homogeneity = 0.9,
                                                    double shape_energy = 0.4) {
    return {Kind::limited_unconditional, alpha, homogeneity, shape_energy};
  }

  bool limited() const { return kind == Kind::limited_average_energy || kind == Kind::limited_unconditional; }
  bool needs_decrease() const { return kind == Kind::average_energy || kind == Kind::limited_average_energy; }

  /// Throws Invalid_parameter unless alpha and the limits are in range.
  void check() const {
    auto bad = [](double v, double lo, double hi) { return !(v >= lo && v <= hi); };
    if (bad(alpha, 0, 1) || bad(homogeneity_limit, 0, 1) || bad(shape_energy_limit, 0, 1)) {
      std::ostringstream s;
      s << "acceptance criterion out of range: alpha " << alpha << ", homogeneity " << homogeneity_limit
        << ", shape energy " << shape_energy_limit << " must all be in [0, 1]";
      throw Invalid_parameter(s.str());
    }
  }
};

/// One element after a trial change, as the Limited criteria judge it.
struct Element_outcome {
  double homogeneity;
  double shape_energy;
  /// The same element before the change, if it existed (a moved copy).
  std::optional<double> homogeneity_before, shape_energy_before;
};

/// A trial change as a criterion sees it.
struct Trial_change {
  bool legal = true;
  double delta_energy = 0;
  std::vector<Element_outcome> after; // needed by the Limited criteria only
};

/// Whether `change` meets the Limited criteria's limits.
inline bool within_limits(const Acceptance_criterion& c, const Trial_change& change) {
  for (const Element_outcome& e : change.after) {
    const bool ok = e.homogeneity >= c.homogeneity_limit && e.shape_energy <= c.shape_energy_limit;
    if (ok) continue;
    const bool not_worse = e.homogeneity_before && e.shape_energy_before &&
                           e.homogeneity >= *e.homogeneity_before && e.shape_energy <= *e.shape_energy_before;
    if (!not_worse) return false;
  }
  return true;
}

/// The index of the change `criterion` accepts among `changes`, if any.
inline std::optional<std::size_t> choose_change(const Acceptance_criterion& criterion,
                                                const std::vector<Trial_change>& changes) {
  std::optional<std::size_t> best;
  for (std::size_t k = 0; k < changes.size(); ++k) {
    const Trial_change& c = changes[k];
    if (!c.legal || !std::isfinite(c.delta_energy)) continue;
    if (criterion.limited() && !within_limits(criterion, c)) continue;
    if (!best || c.delta_energy < changes[*best].delta_energy) best = k;
  }
  if (best && criterion.needs_decrease() && !(changes[*best].delta_energy < 0)) return std::nullopt;
  return best;
}

} // namespace phasemesh

#endif // PHASEMESH_ACCEPTANCE_CRITERIA_H
