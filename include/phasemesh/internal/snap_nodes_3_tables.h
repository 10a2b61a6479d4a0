// phasemesh/internal/snap_nodes_3_tables.h -- OOF3D's Snap Nodes patterns as
// data (csnapnodes.C and canonicalorder.C of usnistgov/OOF3D, commit
// 7614f8ea; doc/method_3.md section 10). Not documented API.
//
// A tetrahedron's snap signature is the set of its edges (VTK's numbering)
// that have a transition point. Each signature of one to four edges has a
// pattern: its priority (lower goes first), the tetrahedron's corners in the
// pattern's canonical order, the signature's edges in canonical order (whose
// transition points are the pattern's points 0, 1, ...), and an ordered list
// of candidate moves, each moving some canonical corners to some points. A
// move is a candidate only if none of its nodes has been snapped before.
// Points past the edges are averages: the two-adjacent-edges pattern's point
// 2 is the mean of points 0 and 1, the three-edges-at-a-node pattern's point
// 3 the mean of points 0, 1 and 2.
#ifndef PHASEMESH_INTERNAL_SNAP_NODES_3_TABLES_H
#define PHASEMESH_INTERNAL_SNAP_NODES_3_TABLES_H

#include <phasemesh/energy_3.h>

#include <array>
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {

/// One node of a move: canonical corner `corner` goes to point `point`.
struct Snap_3_step {
  std::uint8_t corner, point;
};
using Snap_3_move = std::vector<Snap_3_step>;

enum class Snap_3_family { one_edge, two_adjacent, two_opposite, triangle, zigzag, one_node, four_1, four_2 };

struct Snap_3_pattern {
  Snap_3_family family;
  int priority;
  std::vector<std::uint8_t> corners; ///< canonical corner order
  std::vector<std::uint8_t> edges;   ///< canonical edge order (points 0, 1, ...)
};

/// The candidate moves of each family, in OOF3D's order.
inline const std::vector<Snap_3_move>& snap_3_moves(Snap_3_family family) {
  using M = std::vector<Snap_3_move>;
  static const M one_edge = {{{0, 0}}, {{1, 0}}};
  static const M two_adjacent = {{{0, 0}}, {{0, 0}, {2, 1}}, {{1, 2}}, {{1, 0}}, {{1, 1}}, {{2, 1}}};
  static const M two_opposite = {{{0, 0}}, {{0, 0}, {2, 1}}, {{0, 0}, {3, 1}},
                                 {{1, 0}}, {{1, 0}, {2, 1}}, {{1, 0}, {3, 1}}};
  static const M triangle = {{{0, 0}}, {{0, 2}},
                             {{0, 0}, {1, 1}}, {{0, 2}, {1, 0}}, {{0, 2}, {1, 1}},
                             {{0, 0}, {1, 1}, {2, 2}}, {{0, 2}, {1, 0}, {2, 1}},
                             {{0, 0}, {2, 1}}, {{0, 0}, {2, 2}}, {{0, 2}, {2, 1}},
                             {{1, 0}}, {{1, 1}},
                             {{1, 0}, {2, 1}}, {{1, 0}, {2, 2}}, {{1, 1}, {2, 2}},
                             {{2, 1}}, {{2, 2}}};
  static const M zigzag = {{{0, 0}},
                           {{0, 0}, {1, 1}}, {{0, 0}, {1, 1}, {2, 2}}, {{0, 0}, {1, 1}, {3, 2}},
                           {{0, 0}, {2, 1}}, {{0, 0}, {2, 2}}, {{0, 0}, {2, 1}, {3, 2}},
                           {{0, 0}, {3, 2}},
                           {{1, 0}}, {{1, 1}},
                           {{1, 0}, {2, 1}}, {{1, 0}, {2, 2}}, {{1, 1}, {2, 2}},
                           {{1, 0}, {3, 2}}, {{1, 1}, {3, 2}},
                           {{2, 1}}, {{2, 2}}, {{2, 1}, {3, 2}},
                           {{3, 2}}};
  static const M one_node = {{{3, 3}}, {{3, 0}}, {{3, 1}}, {{3, 2}}, {{0, 0}, {1, 1}, {2, 2}}};
  static const M four_1 = {{{0, 0}},
                           {{0, 0}, {1, 1}}, {{0, 0}, {1, 3}},
                           {{0, 0}, {1, 1}, {2, 2}}, {{0, 0}, {1, 3}, {2, 1}}, {{0, 0}, {1, 3}, {2, 2}},
                           {{0, 0}, {1, 1}, {2, 2}, {3, 3}},
                           {{0, 0}, {1, 1}, {3, 2}}, {{0, 0}, {1, 1}, {3, 3}}, {{0, 0}, {1, 3}, {3, 2}},
                           {{0, 0}, {2, 1}}, {{0, 0}, {2, 2}},
                           {{0, 0}, {2, 1}, {3, 2}}, {{0, 0}, {2, 1}, {3, 3}}, {{0, 0}, {2, 2}, {3, 3}},
                           {{0, 0}, {3, 2}}, {{0, 0}, {3, 3}},
                           {{1, 0}}, {{1, 1}}, {{1, 3}},
                           {{1, 0}, {2, 1}}, {{1, 0}, {2, 2}}, {{1, 1}, {2, 2}}, {{1, 3}, {2, 1}}, {{1, 3}, {2, 2}},
                           {{1, 0}, {2, 1}, {3, 2}}, {{1, 0}, {2, 1}, {3, 3}}, {{1, 0}, {2, 2}, {3, 3}},
                           {{1, 1}, {2, 2}, {3, 3}}, {{1, 3}, {2, 1}, {3, 2}},
                           {{1, 0}, {3, 2}}, {{1, 0}, {3, 3}}, {{1, 1}, {3, 2}}, {{1, 1}, {3, 3}}, {{1, 3}, {3, 2}},
                           {{2, 1}}, {{2, 2}},
                           {{2, 1}, {3, 2}}, {{2, 1}, {3, 3}}, {{2, 2}, {3, 3}},
                           {{3, 2}}, {{3, 3}}};
  // OOF3D lists (0:3, 1:0, 2:2) twice here; the copy, which can only tie with
  // itself, is left out.
  static const M four_2 = {{{0, 0}}, {{0, 3}},
                           {{0, 0}, {1, 1}}, {{0, 3}, {1, 0}}, {{0, 3}, {1, 1}},
                           {{0, 0}, {1, 1}, {2, 2}}, {{0, 3}, {1, 0}, {2, 2}}, {{0, 3}, {1, 1}, {2, 2}},
                           {{0, 0}, {1, 1}, {2, 2}, {3, 3}}, {{0, 3}, {1, 0}, {2, 1}, {3, 2}},
                           {{0, 0}, {1, 1}, {3, 2}}, {{0, 0}, {1, 1}, {3, 3}}, {{0, 3}, {1, 0}, {3, 2}},
                           {{0, 3}, {1, 1}, {3, 2}},
                           {{0, 0}, {2, 1}}, {{0, 0}, {2, 2}}, {{0, 3}, {2, 1}}, {{0, 3}, {2, 2}},
                           {{0, 0}, {2, 1}, {3, 2}}, {{0, 0}, {2, 1}, {3, 3}}, {{0, 0}, {2, 2}, {3, 3}},
                           {{0, 3}, {2, 1}, {3, 2}},
                           {{0, 0}, {3, 2}}, {{0, 0}, {3, 3}}, {{0, 3}, {3, 2}},
                           {{1, 0}}, {{1, 1}},
                           {{1, 0}, {2, 1}}, {{1, 0}, {2, 2}}, {{1, 1}, {2, 2}},
                           {{1, 0}, {2, 1}, {3, 2}}, {{1, 0}, {2, 2}, {3, 3}}, {{1, 1}, {2, 2}, {3, 3}},
                           {{1, 0}, {3, 2}}, {{1, 0}, {3, 3}}, {{1, 1}, {3, 2}}, {{1, 1}, {3, 3}},
                           {{2, 1}}, {{2, 2}},
                           {{2, 1}, {3, 2}}, {{2, 1}, {3, 3}}, {{2, 2}, {3, 3}},
                           {{3, 2}}, {{3, 3}}};
  switch (family) {
  case Snap_3_family::one_edge: return one_edge;
  case Snap_3_family::two_adjacent: return two_adjacent;
  case Snap_3_family::two_opposite: return two_opposite;
  case Snap_3_family::triangle: return triangle;
  case Snap_3_family::zigzag: return zigzag;
  case Snap_3_family::one_node: return one_node;
  case Snap_3_family::four_1: return four_1;
  default: return four_2;
  }
}

/// The pattern of a signature (a bit per edge), or nullptr for none (no
/// edge, or five or six).
inline const Snap_3_pattern* snap_3_pattern(unsigned signature) {
  static const std::array<Snap_3_pattern, 64> table = [] {
    std::array<Snap_3_pattern, 64> t{};
    for (auto& p : t) p.priority = -1;
    auto bits = [](std::initializer_list<int> edges) {
      unsigned b = 0;
      for (int e : edges) b |= 1u << e;
      return b;
    };
    using F = Snap_3_family;
    auto ends = [](int e) {
      return std::vector<std::uint8_t>{std::uint8_t(tetrahedron_edges[e][0]), std::uint8_t(tetrahedron_edges[e][1])};
    };
    // One edge (priority 5): the corners are the edge's ends, in VTK's order.
    for (int e = 0; e < 6; ++e) t[1u << e] = {F::one_edge, 5, ends(e), {std::uint8_t(e)}};
    // Two opposite edges (5): the first edge's ends, then the second's.
    for (auto [a, b] : {std::pair<int, int>{0, 5}, {1, 3}, {2, 4}}) {
      std::vector<std::uint8_t> corners = ends(a);
      for (auto c : ends(b)) corners.push_back(c);
      t[bits({a, b})] = {F::two_opposite, 5, corners, {std::uint8_t(a), std::uint8_t(b)}};
    }
    // Two adjacent edges (4): three canonical corners; the edges as signed.
    const struct { int a, b; std::array<std::uint8_t, 3> corners; } adjacent[] = {
        {0, 1, {0, 1, 2}}, {0, 2, {1, 0, 2}}, {0, 3, {1, 0, 3}}, {0, 4, {0, 1, 3}}, {1, 2, {1, 2, 0}}, {1, 4, {2, 1, 3}},
        {1, 5, {1, 2, 3}}, {2, 3, {2, 0, 3}}, {2, 5, {0, 2, 3}}, {3, 4, {0, 3, 1}}, {3, 5, {0, 3, 2}}, {4, 5, {1, 3, 2}}};
    for (const auto& x : adjacent)
      t[bits({x.a, x.b})] = {F::two_adjacent, 4, {x.corners.begin(), x.corners.end()},
                             {std::uint8_t(x.a), std::uint8_t(x.b)}};
    // Three and four edges: canonical corners and edges.
    struct Row {
      F family;
      int priority;
      std::vector<int> signature;
      std::vector<std::uint8_t> corners, edges;
    };
    const Row rows[] = {
        {F::triangle, 3, {0, 3, 4}, {1, 0, 3}, {0, 3, 4}},
        {F::triangle, 3, {0, 1, 2}, {0, 1, 2}, {0, 1, 2}},
        {F::triangle, 3, {2, 3, 5}, {2, 0, 3}, {2, 3, 5}},
        {F::triangle, 3, {1, 4, 5}, {2, 1, 3}, {1, 4, 5}},
        {F::zigzag, 3, {0, 2, 4}, {2, 0, 1, 3}, {2, 0, 4}},
        {F::zigzag, 3, {0, 1, 5}, {0, 1, 2, 3}, {0, 1, 5}},
        {F::zigzag, 3, {0, 1, 3}, {3, 0, 1, 2}, {3, 0, 1}},
        {F::zigzag, 3, {1, 2, 4}, {3, 1, 2, 0}, {4, 1, 2}},
        {F::zigzag, 3, {0, 2, 5}, {3, 2, 0, 1}, {5, 2, 0}},
        {F::zigzag, 3, {1, 2, 3}, {1, 2, 0, 3}, {1, 2, 3}},
        {F::zigzag, 3, {1, 3, 5}, {1, 2, 3, 0}, {1, 5, 3}},
        {F::zigzag, 3, {2, 3, 4}, {2, 0, 3, 1}, {2, 3, 4}},
        {F::zigzag, 3, {0, 4, 5}, {0, 1, 3, 2}, {0, 4, 5}},
        {F::zigzag, 3, {1, 3, 4}, {2, 1, 3, 0}, {1, 4, 3}},
        {F::zigzag, 3, {0, 3, 5}, {1, 0, 3, 2}, {0, 3, 5}},
        {F::zigzag, 3, {2, 4, 5}, {0, 2, 3, 1}, {2, 5, 4}},
        {F::one_node, 1, {3, 4, 5}, {1, 2, 0, 3}, {4, 5, 3}},
        {F::one_node, 1, {0, 1, 4}, {3, 0, 2, 1}, {4, 0, 1}},
        {F::one_node, 1, {0, 2, 3}, {3, 2, 1, 0}, {3, 2, 0}},
        {F::one_node, 1, {1, 2, 5}, {3, 1, 0, 2}, {5, 1, 2}},
        {F::four_1, 2, {0, 1, 3, 4}, {2, 1, 0, 3}, {1, 0, 3, 4}},
        {F::four_1, 2, {0, 2, 3, 4}, {2, 0, 3, 1}, {2, 3, 4, 0}},
        {F::four_1, 2, {0, 3, 4, 5}, {2, 3, 1, 0}, {5, 4, 0, 3}},
        {F::four_1, 2, {0, 1, 4, 5}, {0, 1, 3, 2}, {0, 4, 5, 1}},
        {F::four_1, 2, {1, 2, 4, 5}, {0, 2, 1, 3}, {2, 1, 4, 5}},
        {F::four_1, 2, {1, 3, 4, 5}, {0, 3, 2, 1}, {3, 5, 1, 4}},
        {F::four_1, 2, {0, 2, 3, 5}, {1, 0, 2, 3}, {0, 2, 5, 3}},
        {F::four_1, 2, {1, 2, 3, 5}, {1, 2, 3, 0}, {1, 5, 3, 2}},
        {F::four_1, 2, {2, 3, 4, 5}, {1, 3, 0, 2}, {4, 3, 2, 5}},
        {F::four_1, 2, {0, 1, 2, 3}, {3, 0, 1, 2}, {3, 0, 1, 2}},
        {F::four_1, 2, {0, 1, 2, 4}, {3, 1, 2, 0}, {4, 1, 2, 0}},
        {F::four_1, 2, {0, 1, 2, 5}, {3, 2, 0, 1}, {5, 2, 0, 1}},
        {F::four_2, 3, {1, 2, 3, 4}, {0, 1, 3, 2}, {2, 3, 4, 1}},
        {F::four_2, 3, {0, 2, 4, 5}, {1, 2, 3, 0}, {0, 4, 5, 2}},
        {F::four_2, 3, {0, 1, 3, 5}, {1, 3, 0, 2}, {1, 0, 3, 5}},
    };
    for (const auto& r : rows) {
      unsigned b = 0;
      for (int e : r.signature) b |= 1u << e;
      t[b] = {r.family, r.priority, r.corners, r.edges};
    }
    return t;
  }();
  const Snap_3_pattern& p = table[signature & 63u];
  return p.priority < 0 ? nullptr : &p;
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_SNAP_NODES_3_TABLES_H
