// phasemesh/internal/local_change.h -- a general local change of a skeleton:
// remove some elements, add polygons over (some of) their nodes, move nodes,
// drop nodes merged into others. Used by Rationalize. Not documented API.
//
// Evaluation measures the added polygons (with the moves applied) against the
// removed elements (deltaE = mean E added - mean E removed), and can keep
// those measures for the change's application: an added element whose
// corners come in the order measured is not measured again. Applying removes
// the elements with Euler::remove_face, which also deletes nodes and edges
// left alone; a node the new polygons need that was deleted so is made again
// with its point, pin and mobility. If a polygon does not fit (the change
// would make the mesh non-manifold) everything is put back.
#ifndef PHASEMESH_INTERNAL_LOCAL_CHANGE_H
#define PHASEMESH_INTERNAL_LOCAL_CHANGE_H

#include <phasemesh/acceptance_criteria.h>
#include <phasemesh/groups.h>
#include <phasemesh/internal/node_mover.h>

#include <CGAL/boost/graph/Euler_operations.h>

#include <boost/container/small_vector.hpp>

#include <algorithm>
#include <map>
#include <optional>
#include <vector>

namespace phasemesh {
namespace internal {

/// A polygon's nodes or corners, in place up to four (a skeleton's elements),
/// so that building and measuring a candidate allocates little.
template <class T>
using Polygon_of = boost::container::small_vector<T, 4>;

template <class Mesh>
struct Local_change {
  using Vertex = typename Mesh::Vertex_index;
  using Face = typename Mesh::Face_index;
  std::vector<Face> remove;
  std::vector<Polygon_of<Vertex>> add;
  std::vector<std::pair<Vertex, typename Mesh::Point>> moves;
  std::vector<Vertex> dropped; ///< nodes merged away: no added polygon uses them
};

template <class Mesh>
Polygon_of<typename Mesh::Vertex_index> face_vertices(const Mesh& mesh, typename Mesh::Face_index f) {
  Polygon_of<typename Mesh::Vertex_index> v;
  for (auto x : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) v.push_back(x);
  return v;
}

/// Appends the vertices of f to `polygons` as a new polygon, built in place:
/// moving a small_vector into a container makes g++ 12 at -O3 warn of a
/// memcpy past its inline storage (-Wstringop-overread, wrongly).
template <class Mesh, class Polygons>
void append_face_vertices(const Mesh& mesh, typename Mesh::Face_index f, Polygons& polygons) {
  auto& v = polygons.emplace_back();
  for (auto x : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) v.push_back(x);
}

/// (from, to) node pairs to merge, in place up to two (Rationalize's most).
template <class Mesh>
using Merges = boost::container::small_vector<std::pair<typename Mesh::Vertex_index, typename Mesh::Vertex_index>, 2>;

/// The change that merges each `from` node into its `to` node: every element
/// at a merged node is replaced by its polygon with the node renamed, repeated
/// nodes dropped, and polygons of fewer than three nodes dropped.
template <class Mesh>
Local_change<Mesh> merge_change(const Mesh& mesh, const Merges<Mesh>& merges) {
  using Vertex = typename Mesh::Vertex_index;
  Local_change<Mesh> c;
  // The node v becomes (the last merge of v wins).
  auto renamed = [&](Vertex v) {
    for (auto m = merges.rbegin(); m != merges.rend(); ++m)
      if (m->first == v) return m->second;
    return v;
  };
  for (const auto& [from, to] : merges) {
    c.dropped.push_back(from);
    for (auto h : CGAL::halfedges_around_target(mesh.halfedge(from), mesh))
      if (!mesh.is_border(h) && std::find(c.remove.begin(), c.remove.end(), mesh.face(h)) == c.remove.end())
        c.remove.push_back(mesh.face(h));
  }
  for (auto f : c.remove) {
    Polygon_of<Vertex> polygon;
    for (Vertex v : face_vertices(mesh, f)) {
      const Vertex w = renamed(v);
      if (polygon.empty() || polygon.back() != w) polygon.push_back(w);
    }
    while (polygon.size() > 1 && polygon.front() == polygon.back()) polygon.pop_back();
    if (polygon.size() >= 3) c.add.push_back(polygon);
  }
  return c;
}

/// Evaluates `c`; if `measures` is given, it receives the measure of each
/// polygon of c.add (for apply_local_change).
///
/// With `beat`, the caller only wants to know whether deltaE < beat (the
/// best of the changes so far, or 0 under a criterion that needs a
/// decrease; not with the Limited criteria): a change with an illegal polygon
/// is returned illegal before any area is computed, and one whose deltaE
/// with every homogeneity part left out (a lower bound) is already above
/// `beat` is returned with that bound as its delta_energy and no areas
/// computed. Neither can be the change a criterion chooses.
template <class Mover, class Mesh>
Trial_change evaluate_local_change(Mover& mover, const Mesh& mesh, const Local_change<Mesh>& c,
                                   std::vector<typename Mover::Measure>* measures = nullptr,
                                   std::optional<double> beat = std::nullopt) {
  Trial_change change;
  if (measures) measures->clear();
  if (c.remove.empty()) {
    change.legal = false;
    return change;
  }
  double before = 0;
  for (auto f : c.remove) before += mover.energy(mover.measure(f));
  // Where v is with the moves applied (the first move of v counts).
  auto point_of = [&](typename Mesh::Vertex_index v) -> const typename Mesh::Point& {
    for (const auto& [w, p] : c.moves)
      if (w == v) return p;
    return mesh.point(v);
  };
  boost::container::small_vector<Polygon_of<typename Mesh::Point>, 8> corners;
  boost::container::small_vector<typename Mover::Measure, 8> shapes;
  double lower = 0;
  for (const auto& polygon : c.add) {
    // (built in place: see append_face_vertices)
    Polygon_of<typename Mesh::Point>& p = corners.emplace_back();
    for (auto v : polygon) p.push_back(point_of(v));
    shapes.push_back(mover.measure_polygon_shape(p));
    if (shapes.back().illegal) {
      change.legal = false;
      if (beat) return change;
    } else {
      lower += mover.energy_lower_bound(shapes.back());
    }
  }
  const double mean_before = before / double(c.remove.size());
  if (beat && change.legal) {
    const double bound = (c.add.empty() ? 0.0 : lower / double(c.add.size())) - mean_before;
    if (bound > *beat) {
      change.delta_energy = bound;
      return change;
    }
  }
  double after = 0;
  for (std::size_t k = 0; k < c.add.size(); ++k) {
    auto& m = shapes[k];
    mover.complete_polygon_measure(m, corners[k]);
    if (measures) measures->push_back(m);
    after += mover.energy(m);
    if (mover.criterion().limited()) change.after.push_back({m.homogeneity, m.shape, std::nullopt, std::nullopt});
  }
  change.delta_energy = (c.add.empty() ? 0.0 : after / double(c.add.size())) - mean_before;
  return change;
}

/// Applies `c`; returns the added faces, or nothing (the mesh as it was,
/// up to node indices) if the polygons do not fit. The added faces are in the
/// groups of every removed one, and a remade node keeps its own (`groups`:
/// the mesh's, phasemesh/groups.h). `measures`, if given, are
/// evaluate_local_change's measures of c.add: an added face whose corners
/// start where its polygon does keeps its measure (the same corners in the
/// same order give the same numbers); any other is measured when needed.
template <class Mover, class Mesh>
std::optional<std::vector<typename Mesh::Face_index>> apply_local_change(
    Mover& mover, Mesh& mesh, const Local_change<Mesh>& c, const Group_membership<Mesh>& groups,
    const std::vector<typename Mover::Measure>* measures = nullptr) {
  using Face = typename Mesh::Face_index;
  using Vertex = typename Mesh::Vertex_index;
  auto pinned = pinned_map(mesh);
  auto mobility = mobility_map(mesh);
  using Membership = typename Group_membership<Mesh>::Membership;
  struct Node {
    typename Mesh::Point point;
    bool pinned;
    Mobility mobility;
    Membership groups;
  };
  std::map<Vertex, Node> nodes;
  std::vector<Polygon_of<Vertex>> saved;
  std::vector<Membership> saved_groups;
  for (Face f : c.remove) {
    append_face_vertices(mesh, f, saved);
    saved_groups.push_back(groups.common(std::vector<Face>{f}));
    for (Vertex v : saved.back()) nodes[v] = {mesh.point(v), get(pinned, v), get(mobility, v), groups.of(v)};
  }
  const Membership common = groups.common(c.remove);
  for (const auto& polygon : c.add)
    for (Vertex v : polygon) nodes[v] = {mesh.point(v), get(pinned, v), get(mobility, v), groups.of(v)};
  for (Face f : c.remove) {
    mover.forget(f);
    CGAL::Euler::remove_face(mesh.halfedge(f), mesh);
  }
  std::map<Vertex, Vertex> remade;
  auto alive = [&](Vertex v) {
    if (!mesh.is_removed(v)) return v;
    auto found = remade.find(v);
    if (found != remade.end()) return found->second;
    const Vertex w = mesh.add_vertex(nodes[v].point);
    put(pinned, w, nodes[v].pinned);
    put(mobility, w, nodes[v].mobility);
    groups.give(w, nodes[v].groups);
    remade[v] = w;
    return w;
  };
  // The first corner of each added face (in the order of its polygon).
  std::vector<Vertex> first_corner;
  auto add_all = [&](const std::vector<Polygon_of<Vertex>>& polygons, std::vector<Face>& added) {
    for (const auto& polygon : polygons) {
      Polygon_of<Vertex> live;
      for (Vertex v : polygon) live.push_back(alive(v));
      const Face f = mesh.add_face(live);
      if (f == Mesh::null_face()) return false;
      added.push_back(f);
      first_corner.push_back(live.front());
    }
    return true;
  };
  std::vector<Face> added;
  bool fits = add_all(c.add, added);
  for (Vertex v : c.dropped)
    if (fits && !mesh.is_removed(v) && mesh.halfedge(v) != Mesh::null_halfedge()) fits = false;
  if (!fits) {
    for (Face f : added) CGAL::Euler::remove_face(mesh.halfedge(f), mesh);
    std::vector<Face> restored;
    add_all(saved, restored);
    for (std::size_t k = 0; k < restored.size(); ++k) groups.give(std::vector<Face>{restored[k]}, saved_groups[k]);
    for (Face f : restored) mover.forget(f);
    return std::nullopt;
  }
  for (Vertex v : c.dropped)
    if (!mesh.is_removed(v)) mesh.remove_vertex(v);
  for (const auto& [v, p] : c.moves) {
    const Vertex w = alive(v);
    mesh.point(w) = p;
    put(mobility, w, boundary_mobility(p, mover.runs().domain()));
    for (auto h : CGAL::halfedges_around_target(mesh.halfedge(w), mesh))
      if (!mesh.is_border(h)) mover.forget(mesh.face(h));
  }
  groups.give(added, common);
  for (std::size_t k = 0; k < added.size(); ++k) {
    const Face f = added[k];
    if (measures && measures->size() == added.size() && mesh.target(mesh.halfedge(f)) == first_corner[k])
      mover.remember(f, (*measures)[k]);
    else
      mover.forget(f);
  }
  return added;
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_LOCAL_CHANGE_H
