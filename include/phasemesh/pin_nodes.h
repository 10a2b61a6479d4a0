// phasemesh/pin_nodes.h -- pinning nodes so that no modifier moves them
// (OOF2's OOF.Skeleton.PinNodes, doc/method.md section 1.2).
//
// pin_nodes / unpin_nodes set v:pinned for the given node indices (mesh
// order); unpin_all_nodes clears it; pin_internal_boundary_nodes pins every
// node whose elements do not all have the same dominant category (OOF2's Pin
// Internal Boundary Nodes; illegal elements count as category -1). Each
// returns the number of nodes whose flag it changed. On a periodic skeleton
// (phasemesh/periodicity.h) a node and its partners are pinned and unpinned
// together, as in OOF2, and a side node is on an internal boundary if the
// elements around it and around its partners do not all have one category.
// Throws Invalid_parameter, changing nothing, for an index that is not a
// node.
#ifndef PHASEMESH_PIN_NODES_H
#define PHASEMESH_PIN_NODES_H

#include <phasemesh/category_runs.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/homogeneity.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton.h>

#include <CGAL/boost/graph/iterator.h>

#include <cstddef>
#include <string>
#include <vector>

namespace phasemesh {

namespace internal {

template <class Mesh>
std::size_t set_pinned(Mesh& mesh, const std::vector<std::size_t>& nodes, bool value) {
  std::vector<typename Mesh::Vertex_index> vertex;
  for (auto v : mesh.vertices()) vertex.push_back(v);
  for (std::size_t k : nodes)
    if (k >= vertex.size())
      throw Invalid_parameter("node " + std::to_string(k) + " does not exist (the skeleton has " +
                              std::to_string(vertex.size()) + " nodes)");
  auto pinned = pinned_map(mesh);
  std::vector<typename Mesh::Vertex_index> chosen;
  for (std::size_t k : nodes) chosen.push_back(vertex[k]);
  if (periodicity(mesh) != Periodicity::none) {
    std::vector<bool> in(mesh.num_vertices() + mesh.number_of_removed_vertices(), false);
    for (auto v : chosen) in[std::size_t(v)] = true;
    for (const auto& [a, b] : partner_pairs(mesh, spanned_domain(mesh))) {
      if (in[std::size_t(a)] && !in[std::size_t(b)]) chosen.push_back(b);
      if (in[std::size_t(b)] && !in[std::size_t(a)]) chosen.push_back(a);
    }
  }
  std::size_t changed = 0;
  for (auto v : chosen)
    if (get(pinned, v) != value) {
      put(pinned, v, value);
      ++changed;
    }
  return changed;
}

} // namespace internal

template <class Mesh>
std::size_t pin_nodes(Mesh& mesh, const std::vector<std::size_t>& nodes) {
  return internal::set_pinned(mesh, nodes, true);
}

template <class Mesh>
std::size_t unpin_nodes(Mesh& mesh, const std::vector<std::size_t>& nodes) {
  return internal::set_pinned(mesh, nodes, false);
}

template <class Mesh>
std::size_t unpin_all_nodes(Mesh& mesh) {
  auto pinned = pinned_map(mesh);
  std::size_t changed = 0;
  for (auto v : mesh.vertices())
    if (get(pinned, v)) {
      put(pinned, v, false);
      ++changed;
    }
  return changed;
}

namespace internal {

/// Pins the nodes whose elements do not all have the same category;
/// category[f] is element f's dominant category (-1 if illegal).
template <class Mesh>
std::size_t pin_between_categories(Mesh& mesh, const std::vector<int>& category) {
  auto pinned = pinned_map(mesh);
  const std::size_t slots = mesh.num_vertices() + mesh.number_of_removed_vertices();
  std::vector<int> first(slots, -2);
  std::vector<bool> boundary(slots, false);
  for (auto v : mesh.vertices()) {
    for (auto h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) {
      if (mesh.is_border(h)) continue;
      const int c = category[std::size_t(mesh.face(h))];
      if (first[std::size_t(v)] == -2) first[std::size_t(v)] = c;
      else if (c != first[std::size_t(v)]) boundary[std::size_t(v)] = true;
    }
  }
  if (periodicity(mesh) != Periodicity::none) {
    // a node and its partners share their elements (a corner's relation is a
    // clique, so one pass over the pairs suffices)
    const auto pairs = partner_pairs(mesh, spanned_domain(mesh));
    std::vector<bool> joined = boundary;
    for (const auto& [a, b] : pairs)
      if (first[std::size_t(a)] != first[std::size_t(b)] || boundary[std::size_t(a)] || boundary[std::size_t(b)])
        joined[std::size_t(a)] = joined[std::size_t(b)] = true;
    boundary = joined;
  }
  std::size_t changed = 0;
  for (auto v : mesh.vertices())
    if (boundary[std::size_t(v)] && !get(pinned, v)) {
      put(pinned, v, true);
      ++changed;
    }
  return changed;
}

} // namespace internal

template <class Mesh>
std::size_t pin_internal_boundary_nodes(Mesh& mesh, const Category_runs& runs) {
  std::vector<int> category(mesh.num_faces() + mesh.number_of_removed_faces(), -1);
  const auto [vpm, gt] = internal::mesh_geometry(mesh, parameters::default_values());
  for (auto f : mesh.faces()) {
    const auto e = internal::element_points(f, mesh, vpm);
    if (!is_illegal_polygon(e.point.data(), e.size, gt))
      category[std::size_t(f)] = internal::measured_homogeneity(e.point.data(), e.size, runs, gt).category;
  }
  return internal::pin_between_categories(mesh, category);
}

} // namespace phasemesh

#endif // PHASEMESH_PIN_NODES_H
