// phasemesh/element_targets.h -- which elements a topology modifier works on
// (OOF2's SkelModTargets, doc/method.md section 3.1).
#ifndef PHASEMESH_ELEMENT_TARGETS_H
#define PHASEMESH_ELEMENT_TARGETS_H

#include <phasemesh/exceptions.h>
#include <cstddef>
#include <vector>

namespace phasemesh {

/// The elements a topology modifier (split_quads, ...) works on.
struct Element_targets {
  enum class Kind { all_elements, selected_elements, heterogeneous_elements, badly_shaped_elements };
  Kind kind = Kind::all_elements;
  double threshold = 0.9;            ///< heterogeneous: H < threshold; badly shaped: E_shape > threshold
  std::vector<std::size_t> selected; ///< element indices (mesh order)

  static Element_targets all_elements() { return {}; }
  static Element_targets selected_elements(std::vector<std::size_t> elements) {
    return {Kind::selected_elements, 0.9, std::move(elements)};
  }
  /// Elements with H < threshold (OOF2: 0.9).
  static Element_targets heterogeneous_elements(double threshold = 0.9) {
    return {Kind::heterogeneous_elements, threshold, {}};
  }
  /// Elements with shape energy > threshold (OOF2: 0.4).
  static Element_targets badly_shaped_elements(double threshold = 0.4) {
    return {Kind::badly_shaped_elements, threshold, {}};
  }

  /// Throws Invalid_parameter for a homogeneity threshold outside (0, 1] or
  /// a shape-energy threshold outside [0, 1].
  void check() const {
    if (kind == Kind::heterogeneous_elements && !(threshold > 0 && threshold <= 1))
      throw Invalid_parameter("the homogeneity threshold of the element targets must be in (0, 1]");
    if (kind == Kind::badly_shaped_elements && !(threshold >= 0 && threshold <= 1))
      throw Invalid_parameter("the shape-energy threshold of the element targets must be in [0, 1]");
  }
};

} // namespace phasemesh

#endif // PHASEMESH_ELEMENT_TARGETS_H
