// phasemesh/pin_nodes_3.h -- pinning the nodes of a 3D skeleton (OOF3D's Pin
// Nodes modifiers, doc/method_3.md section 9). A pinned node is never moved by
// a node mover, and Refine keeps it pinned.
//
//   pin_nodes_3(skeleton, nodes, pinned = true)    the listed nodes
//   pin_selected_nodes_3(skeleton, pinned = true)  the skeleton's node selection
//   pin_selected_segments_3(skeleton)              both nodes of every selected segment
//   pin_selected_faces_3(skeleton, coverage)       nodes of the selected faces
//   pin_selected_elements_3(skeleton, coverage)    nodes of the selected elements
//   pin_internal_boundary_nodes_3(skeleton, runs)  nodes whose elements have at
//                                                  least two known dominant categories
//   unpin_all_nodes_3(skeleton), invert_pinned_nodes_3(skeleton)
//   pinned_nodes_3(skeleton) -> the pinned nodes, in index order
//
// Coverage (OOF3D's): all the nodes of the selection; exterior, the nodes on
// its boundary (for faces, the nodes of the segments in one selected face
// only; for elements, the nodes of the faces in one selected element only,
// the box's faces included); interior, the others. Pinning adds to the
// pinned nodes (a pinned node stays pinned). The internal boundary nodes are
// found from each element's dominant category over `runs` (the volume of the
// skeleton's box). A node index out of range is refused (Invalid_parameter)
// before anything is pinned.
#ifndef PHASEMESH_PIN_NODES_3_H
#define PHASEMESH_PIN_NODES_3_H

#include <phasemesh/category_volumes_3.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/node_mover_3.h>
#include <phasemesh/skeleton_3.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace phasemesh {

/// Which nodes of a selection of faces or elements to pin.
enum class Pin_coverage_3 { all, exterior, interior };

/// Pins (or unpins) the listed nodes.
template <class K>
void pin_nodes_3(Skeleton_3<K>& skeleton, const std::vector<std::uint32_t>& nodes, bool pinned = true) {
  for (std::uint32_t n : nodes)
    if (n >= skeleton.number_of_nodes())
      throw Invalid_parameter("node " + std::to_string(n) + " is not a node of the skeleton (it has " +
                              std::to_string(skeleton.number_of_nodes()) + ")");
  for (std::uint32_t n : nodes) skeleton.set_pinned(n, pinned);
}

/// Pins (or unpins) the selected nodes.
template <class K>
void pin_selected_nodes_3(Skeleton_3<K>& skeleton, bool pinned = true) {
  pin_nodes_3(skeleton, skeleton.groups().selected_nodes, pinned);
}

/// Pins both nodes of every selected segment.
template <class K>
void pin_selected_segments_3(Skeleton_3<K>& skeleton) {
  std::vector<std::uint32_t> nodes;
  for (const auto& s : skeleton.groups().selected_segments) nodes.insert(nodes.end(), s.begin(), s.end());
  pin_nodes_3(skeleton, nodes);
}

namespace internal {

/// The nodes of `pieces` (faces or elements as node lists) by coverage: all,
/// exterior (the nodes of the sub-pieces -- segments of faces, faces of
/// elements -- that belong to one piece only) or interior (all less exterior).
template <std::size_t N, std::size_t M>
std::vector<std::uint32_t> covered_nodes(const std::vector<std::array<std::uint32_t, N>>& pieces,
                                         const int (&sub)[N][M], Pin_coverage_3 coverage) {
  std::vector<std::uint32_t> all;
  for (const auto& p : pieces) all.insert(all.end(), p.begin(), p.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  if (coverage == Pin_coverage_3::all) return all;
  std::map<std::array<std::uint32_t, M>, int> count;
  for (const auto& p : pieces)
    for (const auto& s : sub) {
      std::array<std::uint32_t, M> key;
      for (std::size_t k = 0; k < M; ++k) key[k] = p[std::size_t(s[k])];
      std::sort(key.begin(), key.end());
      ++count[key];
    }
  std::vector<std::uint32_t> exterior;
  for (const auto& [key, c] : count)
    if (c == 1) exterior.insert(exterior.end(), key.begin(), key.end());
  std::sort(exterior.begin(), exterior.end());
  exterior.erase(std::unique(exterior.begin(), exterior.end()), exterior.end());
  if (coverage == Pin_coverage_3::exterior) return exterior;
  std::vector<std::uint32_t> interior;
  std::set_difference(all.begin(), all.end(), exterior.begin(), exterior.end(), std::back_inserter(interior));
  return interior;
}

constexpr int triangle_sides[3][2] = {{0, 1}, {1, 2}, {2, 0}};

} // namespace internal

/// Pins the nodes of the selected faces (see the file comment).
template <class K>
void pin_selected_faces_3(Skeleton_3<K>& skeleton, Pin_coverage_3 coverage = Pin_coverage_3::all) {
  pin_nodes_3(skeleton, internal::covered_nodes(skeleton.groups().selected_faces, internal::triangle_sides, coverage));
}

/// Pins the nodes of the selected elements (see the file comment).
template <class K>
void pin_selected_elements_3(Skeleton_3<K>& skeleton, Pin_coverage_3 coverage = Pin_coverage_3::all) {
  std::vector<std::array<std::uint32_t, 4>> elements;
  for (std::uint32_t e : skeleton.groups().selected_elements) {
    if (e >= skeleton.number_of_elements())
      throw Invalid_parameter("element " + std::to_string(e) + " is not an element of the skeleton");
    elements.push_back(skeleton.element(e));
  }
  pin_nodes_3(skeleton, internal::covered_nodes(elements, internal::tetrahedron_faces, coverage));
}

/// Pins the internal boundary nodes: the nodes whose elements have at least
/// two known dominant categories over `runs`. Returns how many nodes it
/// found (pinned before or not).
template <class K>
std::size_t pin_internal_boundary_nodes_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs) {
  internal::check_volume_of_skeleton(skeleton, runs, "pin_internal_boundary_nodes_3");
  const std::vector<std::uint32_t> nodes = internal::internal_boundary_nodes_3(skeleton, [&](std::uint32_t e) {
    const auto& t = skeleton.element(e);
    return homogeneity_3(runs, skeleton.point(t[0]), skeleton.point(t[1]), skeleton.point(t[2]), skeleton.point(t[3]))
        .category;
  });
  pin_nodes_3(skeleton, nodes);
  return nodes.size();
}

/// Unpins every node.
template <class K>
void unpin_all_nodes_3(Skeleton_3<K>& skeleton) {
  for (std::uint32_t n = 0; n < skeleton.number_of_nodes(); ++n) skeleton.set_pinned(n, false);
}

/// Pins the unpinned nodes and unpins the pinned ones.
template <class K>
void invert_pinned_nodes_3(Skeleton_3<K>& skeleton) {
  for (std::uint32_t n = 0; n < skeleton.number_of_nodes(); ++n) skeleton.set_pinned(n, !skeleton.pinned(n));
}

/// The pinned nodes, in index order.
template <class K>
std::vector<std::uint32_t> pinned_nodes_3(const Skeleton_3<K>& skeleton) {
  std::vector<std::uint32_t> nodes;
  for (std::uint32_t n = 0; n < skeleton.number_of_nodes(); ++n)
    if (skeleton.pinned(n)) nodes.push_back(n);
  return nodes;
}

} // namespace phasemesh

#endif // PHASEMESH_PIN_NODES_3_H
