// phasemesh/element_targets.h -- which elements a topology modifier works on
// (OOF2's SkelModTargets, reference/oof2-method.md section 3.1).
#ifndef PHASEMESH_ELEMENT_TARGETS_H
#define PHASEMESH_ELEMENT_TARGETS_H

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
};

} // namespace phasemesh

#endif // PHASEMESH_ELEMENT_TARGETS_H
