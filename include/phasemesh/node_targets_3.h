// phasemesh/node_targets_3.h -- which nodes the 3D node movers try to move
// (OOF3D's FiddleNodesTargets, doc/method_3.md section 8).
//
// Pinned nodes and the box's corners (fixed in all three coordinates) are
// never targets. Every target is computed once, when the mover starts, as
// OOF3D does (Surface Smooth's internal boundary nodes excepted: they are
// found again before every iteration).
#ifndef PHASEMESH_NODE_TARGETS_3_H
#define PHASEMESH_NODE_TARGETS_3_H

#include <phasemesh/exceptions.h>
#include <phasemesh/node_targets.h>

#include <string>

namespace phasemesh {

/// The nodes a 3D node mover works on; selections and groups are the
/// skeleton's own (Skeleton_3_groups).
struct Node_targets_3 {
  enum class Kind {
    all_nodes,              ///< AllNodes
    selected_nodes,         ///< SelectedNodes
    node_group,             ///< NodesInGroup(group)
    selected_elements,      ///< FiddleSelectedElements: the nodes of the selected elements
    heterogeneous_elements, ///< FiddleHeterogeneousElements(threshold): the nodes of elements with H < threshold
    element_group           ///< FiddleElementsInGroup(group)
  };
  Kind kind = Kind::all_nodes;
  double threshold = 0.9;
  std::string group;

  static Node_targets_3 all_nodes() { return {}; }
  static Node_targets_3 selected_nodes() { return {Kind::selected_nodes, 0.9, {}}; }
  static Node_targets_3 node_group(std::string name) { return {Kind::node_group, 0.9, std::move(name)}; }
  static Node_targets_3 selected_elements() { return {Kind::selected_elements, 0.9, {}}; }
  static Node_targets_3 heterogeneous_elements(double threshold = 0.9) {
    return {Kind::heterogeneous_elements, threshold, {}};
  }
  static Node_targets_3 element_group(std::string name) { return {Kind::element_group, 0.9, std::move(name)}; }

  /// Throws Invalid_parameter for a homogeneity threshold outside (0, 1].
  void check() const {
    if (kind == Kind::heterogeneous_elements && !(threshold > 0 && threshold <= 1))
      throw Invalid_parameter("the homogeneity threshold of the node targets must be in (0, 1]");
  }
};

} // namespace phasemesh

#endif // PHASEMESH_NODE_TARGETS_3_H
