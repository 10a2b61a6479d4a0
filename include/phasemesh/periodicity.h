// phasemesh/periodicity.h -- periodic skeletons (OOF2's left-right and
// top-bottom periodicity; doc/periodicity.md).
//
// A periodic skeleton is an ordinary skeleton of [0, W] x [0, H] whose nodes
// on two opposite sides match one to one: for left-right periodicity, every
// node at (0, y) has a partner at (W, y) and the reverse; for top-bottom,
// every node at (x, 0) one at (x, H). No element wraps around, so areas,
// homogeneity and every check work unchanged. The partner relation is
// OOF2's: a side node and its image are partners, and with both
// periodicities the four corners are all partners of one another (six pairs,
// the diagonals among them).
//
// How it is stored. The periodicity is a property of the mesh: a vertex
// property map named "v:periodic_left_right" or "v:periodic_top_bottom"
// (type char, its values unused) is present exactly when the skeleton is
// periodic that way; copying the mesh copies it. The partners themselves are
// not stored: they are the nodes at the matching position, which every
// modifier keeps *exactly* (a node on a periodic side and its partner are
// created together at the same coordinate along the side, and moved
// together). So no index has to be kept up to date through the modifiers'
// topology changes and garbage collections, and check_skeleton
// (phasemesh/is_valid_skeleton.h) checks the matching.
//
//   Periodicity periodicity(mesh);              // none, x, y or xy
//   set_periodicity(mesh, Periodicity::xy);
//   partner_pairs(mesh, domain)                 // OOF2's relation, as node pairs
//   check_partners(mesh, domain) -> std::string // "" if the sides match
#ifndef PHASEMESH_PERIODICITY_H
#define PHASEMESH_PERIODICITY_H

#include <phasemesh/domain.h>
#include <phasemesh/internal/property_maps.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace phasemesh {

/// Which pairs of opposite sides of a skeleton are periodic: x is OOF2's
/// left_right_periodicity, y its top_bottom_periodicity.
enum class Periodicity { none = 0, x = 1, y = 2, xy = 3 };

inline bool periodic_in_x(Periodicity p) { return (int(p) & 1) != 0; }
inline bool periodic_in_y(Periodicity p) { return (int(p) & 2) != 0; }

/// "none", "x", "y" or "xy".
inline const char* to_string(Periodicity p) {
  switch (p) {
  case Periodicity::x: return "x";
  case Periodicity::y: return "y";
  case Periodicity::xy: return "xy";
  default: return "none";
  }
}

namespace internal {
inline const char* periodic_x_name() { return "v:periodic_left_right"; }
inline const char* periodic_y_name() { return "v:periodic_top_bottom"; }
} // namespace internal

/// The periodicity of `mesh` (Periodicity::none unless set_periodicity set one).
template <class Mesh>
Periodicity periodicity(const Mesh& mesh) {
  using V = typename Mesh::Vertex_index;
  const bool x = internal::find_property_map<V, char>(mesh, internal::periodic_x_name()).has_value();
  const bool y = internal::find_property_map<V, char>(mesh, internal::periodic_y_name()).has_value();
  return Periodicity((x ? 1 : 0) | (y ? 2 : 0));
}

/// Makes `mesh` periodic as `p` says (or not periodic). Changes no node: a
/// mesh whose sides do not match is not a valid periodic skeleton
/// (check_partners).
template <class Mesh>
void set_periodicity(Mesh& mesh, Periodicity p) {
  using V = typename Mesh::Vertex_index;
  auto set = [&](const char* name, bool on) {
    const auto found = internal::find_property_map<V, char>(mesh, name);
    if (on && !found) mesh.template add_property_map<V, char>(name, char(0));
    if (!on && found) {
      auto map = *found;
      mesh.remove_property_map(map);
    }
  };
  set(internal::periodic_x_name(), periodic_in_x(p));
  set(internal::periodic_y_name(), periodic_in_y(p));
}

namespace internal {

/// The nodes on one side, sorted by their coordinate along it.
template <class Mesh, class FT>
std::vector<std::pair<FT, typename Mesh::Vertex_index>> side_nodes(const Mesh& mesh, bool vertical,
                                                                   const FT& at) {
  std::vector<std::pair<FT, typename Mesh::Vertex_index>> side;
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    if ((vertical ? p.x() : p.y()) == at) side.emplace_back(vertical ? p.y() : p.x(), v);
  }
  std::sort(side.begin(), side.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return side;
}

/// Whether `p` lies on a side that `periodic` makes periodic.
template <class Point>
bool on_periodic_side(const Point& p, const Domain& domain, Periodicity periodic) {
  using FT = typename CGAL::Kernel_traits<Point>::Kernel::FT;
  return (periodic_in_x(periodic) && (p.x() == FT(0) || p.x() == FT(domain.width))) ||
         (periodic_in_y(periodic) && (p.y() == FT(0) || p.y() == FT(domain.height)));
}

} // namespace internal

/// Why the periodic sides of `mesh` do not match, or "" if they do (and
/// always "" for a mesh that is not periodic): on each periodic pair of
/// sides, the nodes of one side and those of the other must have the same
/// coordinates along the side, no two at the same one. (Then the border
/// segments of the two sides pair up too, since a side's border segments
/// join its consecutive nodes.)
template <class Mesh>
std::string check_partners(const Mesh& mesh, const Domain& domain) {
  using FT = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::FT;
  const Periodicity p = periodicity(mesh);
  auto check = [&](bool vertical) -> std::string {
    const auto a = internal::side_nodes(mesh, vertical, FT(0));
    const auto b = internal::side_nodes(mesh, vertical, vertical ? FT(domain.width) : FT(domain.height));
    const char* sides = vertical ? "left and right" : "bottom and top";
    if (a.size() != b.size()) {
      std::ostringstream s;
      s << "the " << sides << " sides of a periodic skeleton have " << a.size() << " and " << b.size()
        << " nodes";
      return s.str();
    }
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (k > 0 && (a[k].first == a[k - 1].first || b[k].first == b[k - 1].first))
        return std::string("two nodes of the ") + sides + " sides share a position";
      if (a[k].first != b[k].first) {
        std::ostringstream s;
        s << "node " << std::size_t(a[k].second) << " at " << CGAL::to_double(a[k].first) << " along the "
          << (vertical ? "left" : "bottom") << " side has no partner on the " << (vertical ? "right" : "top")
          << " side (node " << std::size_t(b[k].second) << " is at " << CGAL::to_double(b[k].first) << ")";
        return s.str();
      }
    }
    return {};
  };
  if (periodic_in_x(p))
    if (std::string problem = check(true); !problem.empty()) return problem;
  if (periodic_in_y(p))
    if (std::string problem = check(false); !problem.empty()) return problem;
  return {};
}

/// OOF2's partner relation of a valid periodic skeleton, as pairs (a, b)
/// with a < b, sorted: each node on a periodic side with its image, and with
/// both periodicities the four corners with one another. Empty for a mesh
/// that is not periodic.
template <class Mesh>
std::vector<std::pair<typename Mesh::Vertex_index, typename Mesh::Vertex_index>>
partner_pairs(const Mesh& mesh, const Domain& domain) {
  using V = typename Mesh::Vertex_index;
  using FT = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::FT;
  const Periodicity p = periodicity(mesh);
  std::vector<std::pair<V, V>> pairs;
  auto add = [&](V a, V b) { pairs.emplace_back(std::min(a, b), std::max(a, b)); };
  auto match = [&](bool vertical) {
    const auto a = internal::side_nodes(mesh, vertical, FT(0));
    const auto b = internal::side_nodes(mesh, vertical, vertical ? FT(domain.width) : FT(domain.height));
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
      if (a[k].first == b[k].first) add(a[k].second, b[k].second);
  };
  if (periodic_in_x(p)) match(true);
  if (periodic_in_y(p)) match(false);
  if (p == Periodicity::xy) {
    // the diagonals between the corners
    const FT zero(0), width(domain.width), height(domain.height);
    V corner[4] = {V(), V(), V(), V()}; // (0,0), (W,0), (W,H), (0,H)
    for (auto v : mesh.vertices()) {
      const auto& q = mesh.point(v);
      const bool l = q.x() == zero, r = q.x() == width, b = q.y() == zero, t = q.y() == height;
      if (l && b) corner[0] = v;
      if (r && b) corner[1] = v;
      if (r && t) corner[2] = v;
      if (l && t) corner[3] = v;
    }
    if (corner[0] != V() && corner[2] != V()) add(corner[0], corner[2]);
    if (corner[1] != V() && corner[3] != V()) add(corner[1], corner[3]);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

namespace internal {

/// The domain a skeleton spans (its nodes' largest coordinates), for the
/// operations that know the mesh only (pinning); only its width and height
/// are set.
template <class Mesh>
Domain spanned_domain(const Mesh& mesh) {
  Domain d;
  d.width = 0;
  d.height = 0;
  for (auto v : mesh.vertices()) {
    d.width = std::max(d.width, CGAL::to_double(mesh.point(v).x()));
    d.height = std::max(d.height, CGAL::to_double(mesh.point(v).y()));
  }
  return d;
}

} // namespace internal

/// The partners of `v` in a valid periodic skeleton (see partner_pairs):
/// none for a node off the periodic sides, one for a side node, three for a
/// corner of a doubly periodic skeleton.
template <class Mesh>
std::vector<typename Mesh::Vertex_index> partners(const Mesh& mesh, const Domain& domain,
                                                  typename Mesh::Vertex_index v) {
  using V = typename Mesh::Vertex_index;
  using FT = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::FT;
  const Periodicity p = periodicity(mesh);
  std::vector<V> result;
  if (p == Periodicity::none) return result;
  const FT zero(0), width(domain.width), height(domain.height);
  const auto q = mesh.point(v);
  std::vector<std::pair<FT, FT>> images;
  const bool on_x = periodic_in_x(p) && (q.x() == zero || q.x() == width);
  const bool on_y = periodic_in_y(p) && (q.y() == zero || q.y() == height);
  const FT ix = q.x() == zero ? width : zero, iy = q.y() == zero ? height : zero;
  if (on_x) images.emplace_back(ix, q.y());
  if (on_y) images.emplace_back(q.x(), iy);
  if (on_x && on_y) images.emplace_back(ix, iy);
  for (auto u : mesh.vertices())
    for (const auto& [x, y] : images)
      if (mesh.point(u).x() == x && mesh.point(u).y() == y) result.push_back(u);
  return result;
}

} // namespace phasemesh

#endif // PHASEMESH_PERIODICITY_H
