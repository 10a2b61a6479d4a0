// phasemesh/internal/rationalize_3_changes.h -- the engine of rationalize_3:
// a working tetrahedral mesh that changes topology in place, OOF3D's
// provisional changes on it, and RemoveBadTetrahedra's fixes
// (crationalizers.C; doc/method_3.md section 11). Not documented API.
//
// Tet_workspace_3 holds the mesh as index arrays: node positions, fixed
// coordinates and pins, the elements with a dead flag, and every node's live
// elements in increasing index (OOF3D's uid order: an element made later has
// a larger index, as OOF3D's uids grow). Removed elements and nodes stay as
// dead entries until the end, so indices never move during a pass; compact()
// makes the skeleton.
//
// A Tet_change is OOF3D's ProvisionalChanges: nodes moved, elements removed,
// elements made (each from its parents, for the groups; a substituted
// element is made from one parent that it replaces), nodes added (Remove
// Flat's junction) and, for a merge, the node merged away. Its elements
// before are the removed ones, the substituted ones and those around a
// moved node; after, those around a moved node that are not removed and the
// made ones. evaluate() measures it as OOF3D does: illegal if an element
// after is illegal or suspect (energy_3.h), with more suspect elements after
// than before counted apart, and deltaE = mean effective energy after - mean
// before (every element weighs one; sums in OOF3D's uid order). Beyond
// OOF3D, a change is also illegal if it does not conserve the volume of the
// elements it replaces (to 1e-9 relative) or leaves a face of a made element
// in other than one element on the box's boundary or two with opposite
// orientations inside: OOF3D trusts its operations to stay conforming, and
// these two tests keep every accepted change a tiling of the same region.
// And a change that would leave a pinned node in no element (so drop it) is
// refused.
#ifndef PHASEMESH_INTERNAL_RATIONALIZE_3_CHANGES_H
#define PHASEMESH_INTERNAL_RATIONALIZE_3_CHANGES_H

#include <phasemesh/category_volumes_3.h>
#include <phasemesh/energy_3.h>
#include <phasemesh/skeleton_3.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <set>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {

// OOF3D's tables for a tetrahedron's corners (VTK numbering): the face
// opposite a corner, the corner opposite a face, the edge opposite an edge,
// the faces at a corner, the two faces at an edge.
constexpr int opposite_face_3[4] = {1, 2, 0, 3};
constexpr int opposite_corner_3[4] = {2, 0, 1, 3};
constexpr int opposite_edge_3[6] = {5, 3, 4, 1, 2, 0};
constexpr int corner_faces_3[4][3] = {{0, 2, 3}, {0, 1, 3}, {1, 2, 3}, {0, 1, 2}};
constexpr int edge_faces_3[6][2] = {{0, 3}, {1, 3}, {2, 3}, {0, 2}, {0, 1}, {1, 2}};

/// Sorted intersection of two increasing index lists.
inline std::vector<std::uint32_t> sorted_intersection(const std::vector<std::uint32_t>& a,
                                                      const std::vector<std::uint32_t>& b) {
  std::vector<std::uint32_t> out;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

template <class K>
class Tet_workspace_3 {
public:
  using Point = typename K::Point_3;
  using FT = typename K::FT;
  using Node = std::uint32_t;
  using Tet = std::uint32_t;
  using Element = std::array<Node, 4>;
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

  struct Measure {
    Element_homogeneity_3 h;
    double shape = 0;
  };

  Tet_workspace_3(const Skeleton_3<K>& s, const Voxel_runs_3& runs, double alpha, bool float_positions)
      : original_(s), runs_(runs), alpha_(alpha), float_positions_(float_positions) {
    for (Node n = 0; n < s.number_of_nodes(); ++n) {
      point_.push_back(s.point(n));
      fixed_.push_back(s.mobility(n));
      pinned_.push_back(s.pinned(n) ? 1 : 0);
      node_dead_.push_back(0);
    }
    node_tets_.resize(point_.size());
    for (Tet e = 0; e < s.number_of_elements(); ++e) {
      tets_.push_back(s.element(e));
      dead_.push_back(0);
      parents_.push_back({e});
      measure_.push_back(measure_of(tets_.back())); // measured afresh: stored values may be stale
      for (Node n : tets_.back()) node_tets_[n].push_back(e);
    }
  }

  // --- the mesh -------------------------------------------------------------
  const Element& tet(Tet e) const { return tets_[e]; }
  bool dead(Tet e) const { return dead_[e] != 0; }
  const Point& point(Node n) const { return point_[n]; }
  const std::vector<Tet>& tets_of(Node n) const { return node_tets_[n]; }
  const std::vector<std::uint32_t>& parents(Tet e) const { return parents_[e]; }
  const Measure& measure(Tet e) const { return measure_[e]; }
  double energy(Tet e) const { return effective_energy_3(alpha_, measure_[e].h.homogeneity, measure_[e].shape); }
  FT exact_coordinate(const Point& p, int a) const { return a == 0 ? p.x() : a == 1 ? p.y() : p.z(); }

  /// The live elements with both nodes (OOF3D's getSegmentElements).
  std::vector<Tet> segment_tets(Node a, Node b) const { return sorted_intersection(node_tets_[a], node_tets_[b]); }
  /// The live elements with the three nodes.
  std::vector<Tet> face_tets(Node a, Node b, Node c) const {
    return sorted_intersection(segment_tets(a, b), node_tets_[c]);
  }
  /// The element across the face (a, b, c) from e, or none.
  Tet sister(Tet e, Node a, Node b, Node c) const {
    for (Tet t : face_tets(a, b, c))
      if (t != e) return t;
    return none;
  }

  /// OOF3D's movable_x/y/z: not pinned and not fixed in axis a.
  bool movable(Node n, int a) const { return !pinned_[n] && !(fixed_[n] & (1 << a)); }
  /// OOF3D's canMoveTo: every axis movable or unchanged.
  bool can_move_to(Node n, const Point& p) const {
    for (int a = 0; a < 3; ++a)
      if (!movable(n, a) && exact_coordinate(point_[n], a) != exact_coordinate(p, a)) return false;
    return true;
  }

  /// The box face all `nodes` lie on, OOF3D's onOuterFace: 2 a for the
  /// side at 0 of axis a, 2 a + 1 for the side at its size; -1 if none (the
  /// first in that order if several).
  template <class Nodes>
  int outer_face(const Nodes& nodes) const {
    const unsigned flags = outer_flags(nodes);
    for (int i = 0; i < 6; ++i)
      if (flags & (1u << i)) return i;
    return -1;
  }
  /// OOF3D's onOuterEdge: the nodes lie on two box faces at once.
  template <class Nodes>
  bool on_outer_edge(const Nodes& nodes) const {
    const unsigned flags = outer_flags(nodes);
    int count = 0;
    for (int i = 0; i < 6; ++i) count += (flags >> i) & 1u;
    return count >= 2;
  }
  /// Whether p lies on box face `side` (as outer_face numbers them).
  bool on_side(const Point& p, int side) const {
    const int a = side / 2;
    return exact_coordinate(p, a) == (side & 1 ? original_.size()[a] : FT(0));
  }

  /// The mean of the nodes' positions, ((a + b) + c) / n in each coordinate
  /// (OOF3D's center()); a coordinate all the nodes share is kept exactly.
  /// Rounded as positions are kept unless `round` is false.
  template <class Nodes>
  Point mean(const Nodes& nodes, bool round = true) const {
    FT c[3];
    for (int a = 0; a < 3; ++a) {
      const FT first = exact_coordinate(point_[nodes[0]], a);
      bool same = true;
      FT sum(0);
      for (Node n : nodes) {
        sum += exact_coordinate(point_[n], a);
        same = same && exact_coordinate(point_[n], a) == first;
      }
      c[a] = same ? first : sum / FT(double(nodes.size()));
    }
    const Point p(c[0], c[1], c[2]);
    return round ? rounded(p) : p;
  }
  /// p as node positions are kept: rounded to float with float_positions.
  Point rounded(const Point& p) const {
    if (!float_positions_) return p;
    return Point(nearest_float(CGAL::to_double(p.x())), nearest_float(CGAL::to_double(p.y())),
                 nearest_float(CGAL::to_double(p.z())));
  }

  /// A new node at p (OOF3D's addNode: fixed where a coordinate is 0 or the
  /// box's size).
  Node add_node(const Point& p) {
    point_.push_back(p);
    fixed_.push_back(original_.mobility_at(p));
    pinned_.push_back(0);
    node_dead_.push_back(0);
    node_tets_.emplace_back();
    return Node(point_.size() - 1);
  }
  void kill_node(Node n) { node_dead_[n] = 1; }

  // --- geometry in double (OOF3D's, for the angle tests) --------------------
  std::array<Vec3, 4> doubles(const Element& t) const {
    return tetrahedron_doubles(point_[t[0]], point_[t[1]], point_[t[2]], point_[t[3]]);
  }
  bool illegal(const Element& t) const {
    return is_illegal_tetrahedron(point_[t[0]], point_[t[1]], point_[t[2]], point_[t[3]]);
  }
  bool suspect(const Element& t) const {
    return is_suspect_tetrahedron(point_[t[0]], point_[t[1]], point_[t[2]], point_[t[3]]);
  }
  Measure measure_of(const Element& t) const {
    Measure m;
    const Point &a = point_[t[0]], &b = point_[t[1]], &c = point_[t[2]], &d = point_[t[3]];
    m.h = homogeneity_3(runs_, a, b, c, d);
    m.shape = Oof3d_shape_energy_3()(a, b, c, d);
    return m;
  }
  double volume(const Element& t) const { return signed_volume_double(doubles(t)); }

  // Temporary moves, for evaluation.
  void place(Node n, const Point& p) { point_[n] = p; }

  // --- changes ------------------------------------------------------------
  struct Made {
    Element nodes;
    std::vector<std::uint32_t> parents; // original elements, for the groups
    Tet replaces = none;                // a substitution's old element
  };
  struct Tet_change {
    std::vector<std::pair<Node, Point>> moves;
    std::set<Tet> removed;
    std::vector<Made> made;
    std::vector<Node> added_nodes;
    Node merged = none; // a merge's node0, removed on acceptance
    // Derived by evaluate().
    bool legal = false, more_suspect = false;
    double delta = 0;
    std::vector<Tet> before, after_existing;
    std::vector<Measure> after_measures; // after_existing's, then made's
  };

  void move_node(Tet_change& c, Node n, const Point& p) const { c.moves.push_back({n, p}); }
  void remove_tet(Tet_change& c, Tet e) const { c.removed.insert(e); }
  void make_tet(Tet_change& c, const Element& nodes, std::vector<std::uint32_t> parents, Tet replaces = none) const {
    c.made.push_back({nodes, std::move(parents), replaces});
  }
  std::vector<std::uint32_t> parents_of(std::initializer_list<Tet> tets) const {
    std::vector<std::uint32_t> out;
    for (Tet t : tets)
      if (t != none) out.insert(out.end(), parents_[t].begin(), parents_[t].end());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  /// Measures the change (see the file comment) and puts every node back.
  void evaluate(Tet_change& c) const {
    auto& self = const_cast<Tet_workspace_3&>(*this);
    // The elements the change takes out: removed or replaced.
    std::set<Tet> gone(c.removed.begin(), c.removed.end());
    for (const Made& m : c.made)
      if (m.replaces != none) gone.insert(m.replaces);
    std::set<Tet> before = gone, around;
    for (const auto& move : c.moves)
      for (Tet e : node_tets_[move.first]) {
        before.insert(e);
        if (!c.removed.count(e)) around.insert(e);
      }
    // A substituted element is replaced, so not among those after.
    for (const Made& m : c.made)
      if (m.replaces != none) around.erase(m.replaces);
    c.before.assign(before.begin(), before.end());
    c.after_existing.assign(around.begin(), around.end());
    std::size_t suspect_before = 0;
    double energy_before = 0, volume_before = 0;
    for (Tet e : c.before) {
      suspect_before += suspect(tets_[e]);
      energy_before += energy(e);
      volume_before += volume(tets_[e]);
    }
    std::vector<Point> old;
    for (const auto& [n, p] : c.moves) {
      old.push_back(point_[n]);
      self.place(n, p);
    }
    c.legal = true;
    c.after_measures.clear();
    std::size_t suspect_after = 0;
    double volume_after = 0;
    auto element_after = [&](const Element& t) {
      const bool s = suspect(t);
      suspect_after += s;
      if (s || illegal(t)) c.legal = false;
      volume_after += volume(t);
    };
    for (Tet e : c.after_existing) element_after(tets_[e]);
    for (const Made& m : c.made) element_after(m.nodes);
    if (c.legal && !(std::abs(volume_after - volume_before) <= 1e-9 * std::abs(volume_before))) c.legal = false;
    if (c.legal && (!conforming(c, gone) || orphans_pinned_node(c, gone))) c.legal = false;
    if (c.legal) {
      double energy_after = 0;
      auto add = [&](const Element& t) {
        c.after_measures.push_back(measure_of(t));
        const Measure& m = c.after_measures.back();
        energy_after += effective_energy_3(alpha_, m.h.homogeneity, m.shape);
      };
      for (Tet e : c.after_existing) add(tets_[e]);
      for (const Made& m : c.made) add(m.nodes);
      const std::size_t after = c.after_existing.size() + c.made.size();
      c.more_suspect = suspect_after > suspect_before;
      c.delta = (after ? energy_after / double(after) : 0.0) - energy_before / double(c.before.size());
    }
    for (std::size_t i = c.moves.size(); i-- > 0;) self.place(c.moves[i].first, old[i]);
  }

  /// Makes the change (evaluated, legal) part of the mesh.
  void accept(const Tet_change& c) {
    for (const auto& [n, p] : c.moves) {
      point_[n] = p;
      fixed_[n] = Mobility_3(fixed_[n] | original_.mobility_at(p)); // a node moved onto the box's sides
    }
    std::size_t k = 0;
    for (Tet e : c.after_existing) measure_[e] = c.after_measures[k++];
    for (const Made& m : c.made) {
      const Tet e = Tet(tets_.size());
      tets_.push_back(m.nodes);
      dead_.push_back(0);
      parents_.push_back(m.parents);
      measure_.push_back(c.after_measures[k++]);
      for (Node n : m.nodes) node_tets_[n].push_back(e); // the largest index: the lists stay sorted
    }
    auto kill = [&](Tet e) {
      dead_[e] = 1;
      for (Node n : tets_[e]) {
        auto& list = node_tets_[n];
        list.erase(std::lower_bound(list.begin(), list.end(), e));
      }
    };
    for (const Made& m : c.made)
      if (m.replaces != none) kill(m.replaces);
    for (Tet e : c.removed) kill(e);
    if (c.merged != none) node_dead_[c.merged] = 1;
  }

  /// The live mesh as a skeleton: live nodes with an element, in index
  /// order, then live elements in index order. `old_of_node` gets each new
  /// node's index here, `old_of_tet` each new element's.
  Skeleton_3<K> compact(std::vector<Node>& old_of_node, std::vector<Tet>& old_of_tet) const {
    std::vector<Node> renumber(point_.size(), none);
    std::vector<Point> points;
    old_of_node.clear();
    for (Node n = 0; n < point_.size(); ++n)
      if (!node_dead_[n] && !node_tets_[n].empty()) {
        renumber[n] = Node(points.size());
        points.push_back(point_[n]);
        old_of_node.push_back(n);
      }
    std::vector<Element> elements;
    old_of_tet.clear();
    for (Tet e = 0; e < tets_.size(); ++e)
      if (!dead_[e]) {
        Element t;
        for (int i = 0; i < 4; ++i) t[i] = renumber[tets_[e][i]];
        elements.push_back(t);
        old_of_tet.push_back(e);
      }
    Skeleton_3<K> out(original_.size(), std::move(points), std::move(elements));
    for (Node n = 0; n < out.number_of_nodes(); ++n) out.set_pinned(n, pinned_[old_of_node[n]] != 0);
    for (Tet e = 0; e < out.number_of_elements(); ++e) {
      const Measure& m = measure_[old_of_tet[e]];
      out.set_homogeneity(e, m.h.homogeneity);
      out.set_category(e, m.h.category);
      out.set_shape_energy(e, m.shape);
    }
    return out;
  }

private:
  template <class Nodes>
  unsigned outer_flags(const Nodes& nodes) const {
    unsigned flags = 63;
    for (Node n : nodes)
      for (int i = 0; i < 6; ++i)
        if (!on_side(point_[n], i)) flags &= ~(1u << i);
    return flags;
  }

  // Whether the change leaves a pinned node in no element (it would drop
  // out of the mesh: OOF3D's flattening can do that to a node of the box).
  bool orphans_pinned_node(const Tet_change& c, const std::set<Tet>& gone) const {
    for (Tet e : gone)
      for (Node n : tets_[e]) {
        if (!pinned_[n]) continue;
        bool kept = false;
        for (Tet t : node_tets_[n]) kept = kept || !gone.count(t);
        for (const Made& m : c.made) kept = kept || std::find(m.nodes.begin(), m.nodes.end(), n) != m.nodes.end();
        if (!kept) return true;
      }
    return false;
  }

  // Every face of a made element lies, after the change, in exactly one
  // element on the box's boundary or in two with opposite orientations.
  bool conforming(const Tet_change& c, const std::set<Tet>& gone) const {
    for (const Made& m : c.made)
      for (const auto& f : tetrahedron_faces) {
        const Node a = m.nodes[f[0]], b = m.nodes[f[1]], d = m.nodes[f[2]];
        // Orientation of the face as each element lists it: +1 if it lists
        // (a, b, d) cyclically as this one does.
        int count = 0, same = 0;
        auto visit = [&](const Element& t) {
          for (const auto& g : tetrahedron_faces) {
            const std::array<Node, 3> x = {t[g[0]], t[g[1]], t[g[2]]};
            for (int r = 0; r < 3; ++r)
              if (x[r] == a && ((x[(r + 1) % 3] == b && x[(r + 2) % 3] == d) ||
                                (x[(r + 1) % 3] == d && x[(r + 2) % 3] == b))) {
                ++count;
                same += x[(r + 1) % 3] == b;
              }
          }
        };
        if (a >= node_tets_.size() || b >= node_tets_.size() || d >= node_tets_.size()) return false;
        for (Tet t : face_tets(a, b, d))
          if (!gone.count(t)) visit(tets_[t]);
        for (const Made& other : c.made) visit(other.nodes);
        if (count == 1) {
          const std::array<Node, 3> face = {a, b, d};
          if (outer_face(face) < 0) return false;
        } else if (count != 2 || same != 1) {
          return false;
        }
      }
    return true;
  }

  const Skeleton_3<K>& original_; // the skeleton the pass started from: the box, mobility_at
  const Voxel_runs_3& runs_;
  double alpha_;
  bool float_positions_;
  std::vector<Point> point_;
  std::vector<Mobility_3> fixed_;
  std::vector<std::uint8_t> pinned_, node_dead_;
  std::vector<std::vector<Tet>> node_tets_;
  std::vector<Element> tets_;
  std::vector<std::uint8_t> dead_;
  std::vector<std::vector<std::uint32_t>> parents_;
  std::vector<Measure> measure_;
};

/// OOF3D's RemoveBadTetrahedra on a Tet_workspace_3: the angles it looks at
/// (findAngles) and the changes it proposes (fix).
template <class K>
class Bad_tetrahedra_fixer_3 {
public:
  using W = Tet_workspace_3<K>;
  using Node = typename W::Node;
  using Tet = typename W::Tet;
  using Element = typename W::Element;
  using Point = typename W::Point;
  using Change = typename W::Tet_change;

  Bad_tetrahedra_fixer_3(W& w, double acute_deg, double obtuse_deg) : w_(w) {
    const double rad = M_PI / 180.0;
    acute_ = std::cos(acute_deg * rad);
    obtuse_ = std::cos(obtuse_deg * rad);
    small_solid_ = 2 * M_PI * (1.0 - std::cos(0.5 * acute_deg * rad));
    large_solid_ = 2 * M_PI * (1.0 - std::cos(0.5 * obtuse_deg * rad));
  }

  /// The changes for element e: none if no angle is bad (findAndFix), or,
  /// with `forced`, every fix whatever its angles (fixAll, OOF3D's Automatic).
  std::vector<Change> changes(Tet e, bool forced) {
    find_angles(e, forced);
    std::vector<Change> out;
    if (!forced && acute_angles_.empty() && obtuse_angles_.empty() && small_solid_angles_.empty() &&
        large_solid_angles_.empty() && small_dihedral_angles_.empty() && large_dihedral_angles_.empty())
      return out;
    fix(e, out);
    return out;
  }

private:
  // --- findAngles -----------------------------------------------------------
  void find_angles(Tet e, bool forced) {
    acute_angles_.clear();
    obtuse_angles_.clear();
    small_solid_angles_.clear();
    large_solid_angles_.clear();
    small_dihedral_angles_.clear();
    large_dihedral_angles_.clear();
    double acute = acute_, obtuse = obtuse_, small_solid = small_solid_, large_solid = large_solid_;
    if (forced) {
      acute = 0;
      obtuse = 0;
      small_solid = large_solid = 2 * M_PI * (1.0 - std::cos(45 * M_PI / 180.0));
    }
    const auto x = w_.doubles(w_.tet(e));
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) {
        const double c = cos_corner_angle(x, i, j);
        if (c <= obtuse) obtuse_angles_.push_back({i, j});
        if (c >= acute) acute_angles_.push_back({i, j});
      }
    for (int i = 0; i < 4; ++i) {
      const double s = solid_corner_angle(x, i);
      if (s <= small_solid) small_solid_angles_.push_back(i);
      if (s >= large_solid) large_solid_angles_.push_back(i);
    }
    // Three small solid angles: the fourth counts as large.
    if (small_solid_angles_.size() == 3 && large_solid_angles_.empty())
      for (int i = 0; i < 4; ++i)
        if (std::find(small_solid_angles_.begin(), small_solid_angles_.end(), i) == small_solid_angles_.end()) {
          large_solid_angles_.push_back(i);
          break;
        }
    for (int i = 0; i < 6; ++i) {
      const double c = cos_dihedral_angle(x, edge_faces_3[i][0], edge_faces_3[i][1]);
      if (c <= obtuse) large_dihedral_angles_.push_back(i);
      if (c >= acute) small_dihedral_angles_.push_back(i);
    }
  }

  static double clamp_cosine(double c) {
    if (c > 1.0 || (1 - c) < DBL_EPSILON) return 1.0;
    if (c < -1.0 || (c + 1) < DBL_EPSILON) return -1.0;
    return c;
  }
  // The angle at corner j of face i (VTK's faces).
  static double cos_corner_angle(const std::array<Vec3, 4>& x, int i, int j) {
    const int* f = tetrahedron_faces[i];
    const Vec3 s0 = x[f[(j + 2) % 3]] - x[f[j]], s1 = x[f[(j + 1) % 3]] - x[f[j]];
    return clamp_cosine(dot(s0, s1) / (std::sqrt(dot(s0, s0)) * std::sqrt(dot(s1, s1))));
  }
  // Oosterom and Strackee's solid angle at a corner, in [0, 4 pi).
  static double solid_corner_angle(const std::array<Vec3, 4>& x, int corner) {
    const Vec3 c = x[corner];
    const int* f = tetrahedron_faces[opposite_face_3[corner]];
    Vec3 s[3];
    double n[3];
    for (int i = 0; i < 3; ++i) {
      s[i] = x[f[i]] - c;
      n[i] = std::sqrt(dot(s[i], s[i]));
    }
    const double triple = dot(s[0], cross(s[1], s[2]));
    const double d0 = dot(s[1], s[2]), d1 = dot(s[0], s[2]), d2 = dot(s[0], s[1]);
    const double tanhalf = triple / (n[0] * n[1] * n[2] + d0 * n[0] + d1 * n[1] + d2 * n[2]);
    return tanhalf >= 0 ? 2 * std::atan(tanhalf) : 2 * (M_PI - std::atan(tanhalf));
  }
  // VTK's unit normal of face i: (p2 - p1) x (p0 - p1), normalised.
  static Vec3 face_normal(const std::array<Vec3, 4>& x, int i) {
    const int* f = tetrahedron_faces[i];
    Vec3 n = cross(x[f[2]] - x[f[1]], x[f[0]] - x[f[1]]);
    const double length = std::sqrt(dot(n, n));
    if (length != 0) n = {n.x / length, n.y / length, n.z / length};
    return n;
  }
  static double cos_dihedral_angle(const std::array<Vec3, 4>& x, int f1, int f2) {
    const Vec3 a = face_normal(x, f1), b = face_normal(x, f2);
    return clamp_cosine(-dot(a, b));
  }

  // --- the fixes ------------------------------------------------------------
  std::array<Node, 3> face_nodes_sorted(const Element& t, int face) const {
    std::array<Node, 3> f = {t[tetrahedron_faces[face][0]], t[tetrahedron_faces[face][1]], t[tetrahedron_faces[face][2]]};
    std::sort(f.begin(), f.end()); // OOF3D's faces list their nodes by uid
    return f;
  }
  Point midpoint(Node a, Node b, bool round = true) const {
    const std::array<Node, 2> s = {std::min(a, b), std::max(a, b)};
    return w_.mean(s, round);
  }

  void fix(Tet e, std::vector<Change>& out) {
    const Element t = w_.tet(e);
    // Merges across the side opposite each acute face corner, each pair once,
    // in OOF3D's order (the first node ascending, the second descending).
    std::vector<std::pair<Node, Node>> pairs;
    for (const auto& [i, j] : acute_angles_) {
      const Node a = t[tetrahedron_faces[i][(j + 1) % 3]], b = t[tetrahedron_faces[i][(j + 2) % 3]];
      pairs.push_back({std::min(a, b), std::max(a, b)});
    }
    std::sort(pairs.begin(), pairs.end(), [](const auto& p, const auto& q) {
      return p.first != q.first ? p.first < q.first : p.second > q.second;
    });
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (const auto& [a, b] : pairs) {
      merge(a, b, out);
      merge(b, a, out);
    }
    // A large solid angle (or an obtuse face corner): a 2-3 split with the
    // element across the opposite face, or flattening if there is none.
    std::set<int> corners(large_solid_angles_.begin(), large_solid_angles_.end());
    for (const auto& [i, j] : obtuse_angles_) corners.insert(tetrahedron_faces[i][j]);
    for (int corner : corners) {
      const auto face = face_nodes_sorted(t, opposite_face_3[corner]);
      const Tet other = w_.sister(e, face[0], face[1], face[2]);
      if (other != W::none) tet_tet_split(e, corner, face, other, out);
      else tet_none_split(e, t[corner], face, out);
    }
    // Two large dihedral angles on opposite edges: a flat element.
    if (large_dihedral_angles_.size() == 2 &&
        opposite_edge_3[large_dihedral_angles_[0]] == large_dihedral_angles_[1])
      remove_flat(e, large_dihedral_angles_[0], large_dihedral_angles_[1], out);
    if (!large_dihedral_angles_.empty()) flatten_flat_on_boundary(e, out);
  }

  // OOF3D's mergeNode(n0, n1): n0 goes to n1; the elements with both go,
  // those with n0 only are remade with n1.
  void merge(Node n0, Node n1, std::vector<Change>& out) {
    if (!w_.can_move_to(n0, w_.point(n1))) return; // OOF3D's canMergeWith
    const std::vector<Tet> top = w_.segment_tets(n0, n1);
    if (top.empty()) return;
    std::vector<Tet> iso;
    for (Tet x : w_.tets_of(n0))
      if (!std::binary_search(top.begin(), top.end(), x)) iso.push_back(x);
    const Point old = w_.point(n0);
    w_.place(n0, w_.point(n1));
    bool bad = false;
    for (Tet x : iso) bad = bad || w_.illegal(w_.tet(x));
    w_.place(n0, old);
    if (bad) return;
    Change c;
    for (Tet x : iso) {
      Element nodes = w_.tet(x);
      for (Node& n : nodes)
        if (n == n0) n = n1;
      w_.make_tet(c, nodes, w_.parents(x), x);
    }
    for (Tet x : top) w_.remove_tet(c, x);
    c.merged = n0;
    out.push_back(std::move(c));
  }

  // OOF3D's splitTetrahedronInHalf: element x loses the segment (s0, s1)
  // to two halves joined at k; a half squashed on a box face is not made.
  void split_in_half(Change& c, Tet x, Node s0, Node s1, Node k) const {
    w_.remove_tet(c, x);
    for (Node end : {s0, s1}) {
      Element nodes = w_.tet(x);
      for (Node& n : nodes)
        if (n == end) n = k;
      if (w_.outer_face(nodes) < 0) w_.make_tet(c, nodes, w_.parents(x));
    }
  }

  // OOF3D's tetNoneSplit: the face opposite the large angle is on the box.
  void tet_none_split(Tet e, Node obtuse, const std::array<Node, 3>& face, std::vector<Change>& out) {
    const Point centroid = w_.mean(face);
    if (w_.can_move_to(obtuse, centroid)) {
      Change c;
      w_.move_node(c, obtuse, centroid);
      w_.remove_tet(c, e);
      out.push_back(std::move(c));
    }
    for (int i = 0; i < 3; ++i) {
      const Node s0 = face[i], s1 = face[(i + 1) % 3];
      const Point mid = midpoint(s0, s1);
      if (!w_.can_move_to(obtuse, mid)) continue;
      Change c;
      w_.move_node(c, obtuse, mid);
      const Tet collapsed = w_.sister(e, s0, s1, obtuse);
      std::vector<Tet> split;
      for (Tet x : w_.segment_tets(s0, s1))
        if (x != e && x != collapsed) split.push_back(x);
      w_.remove_tet(c, e);
      if (collapsed != W::none) w_.remove_tet(c, collapsed);
      for (Tet x : split) split_in_half(c, x, s0, s1, obtuse);
      out.push_back(std::move(c));
    }
  }

  // OOF3D's tetTetSplit: e and its sister across the face opposite the large
  // angle.
  void tet_tet_split(Tet e, int corner, const std::array<Node, 3>& face, Tet sister, std::vector<Change>& out) {
    const Element t = w_.tet(e);
    const Node obtuse = t[corner];
    Node opposite = W::none;
    for (Node n : w_.tet(sister))
      if (std::find(face.begin(), face.end(), n) == face.end()) opposite = n;
    const auto parents = w_.parents_of({e, sister});
    auto three = [&](Change& c) {
      for (int i = 0; i < 3; ++i) {
        const int* f = tetrahedron_faces[corner_faces_3[corner][i]];
        w_.make_tet(c, {t[f[2]], t[f[1]], t[f[0]], opposite}, parents);
      }
    };
    { // two into three, no node moved
      Change c;
      w_.remove_tet(c, e);
      w_.remove_tet(c, sister);
      three(c);
      out.push_back(std::move(c));
    }
    for (int i = 0; i < 3; ++i) {
      const Node s0 = face[i], s1 = face[(i + 1) % 3];
      const Tet collapsed = w_.sister(e, s0, s1, obtuse);
      std::vector<Tet> split;
      for (Tet x : w_.segment_tets(s0, s1))
        if (x != e && x != collapsed) split.push_back(x);
      const Point mid = midpoint(s0, s1);
      if (!w_.can_move_to(obtuse, mid)) continue;
      Change c;
      w_.move_node(c, obtuse, mid);
      w_.remove_tet(c, e);
      if (collapsed != W::none) w_.remove_tet(c, collapsed);
      for (Tet x : split) split_in_half(c, x, s0, s1, obtuse);
      out.push_back(std::move(c));
    }
    const Point centroid = w_.mean(face);
    if (w_.can_move_to(obtuse, centroid)) {
      Change c;
      w_.move_node(c, obtuse, centroid);
      w_.remove_tet(c, e);
      w_.remove_tet(c, sister);
      three(c);
      out.push_back(std::move(c));
    }
  }

  // OOF3D's removeFlat: a flat element whose opposite edges a and b nearly
  // cross goes; the two edges are split at a new node, as is every element
  // around them.
  void remove_flat(Tet e, int edge_a, int edge_b, std::vector<Change>& out) {
    const Element t = w_.tet(e);
    const Node a0 = t[tetrahedron_edges[edge_a][0]], a1 = t[tetrahedron_edges[edge_a][1]];
    const Node b0 = t[tetrahedron_edges[edge_b][0]], b1 = t[tetrahedron_edges[edge_b][1]];
    // OOF3D's segment centres are not stored: only the junction is rounded.
    const Point ma = midpoint(a0, a1, false), mb = midpoint(b0, b1, false);
    const std::array<Node, 2> sa = {a0, a1}, sb = {b0, b1};
    const bool outer_a = w_.outer_face(sa) >= 0, outer_b = w_.outer_face(sb) >= 0;
    std::vector<Point> points;
    if (outer_a && outer_b) return;
    if (outer_a) points = {w_.rounded(ma)};
    else if (outer_b) points = {w_.rounded(mb)};
    else {
      points = {w_.rounded(ma), w_.rounded(mb)};
      // The midpoint of the midpoints, 0.5 (ma + mb) in each coordinate.
      using FT = typename W::FT;
      FT c[3];
      for (int k = 0; k < 3; ++k) {
        const FT u = w_.exact_coordinate(ma, k), v = w_.exact_coordinate(mb, k);
        c[k] = u == v ? u : (u + v) / FT(2);
      }
      points.push_back(w_.rounded(Point(c[0], c[1], c[2])));
    }
    const std::vector<Tet> around_a = w_.segment_tets(a0, a1), around_b = w_.segment_tets(b0, b1);
    for (const Point& p : points) {
      const Node k = w_.add_node(p);
      Change c;
      c.added_nodes.push_back(k);
      w_.remove_tet(c, e);
      for (Tet x : around_a)
        if (x != e) split_in_half(c, x, a0, a1, k);
      for (Tet x : around_b)
        if (x != e) split_in_half(c, x, b0, b1, k);
      out.push_back(std::move(c));
    }
  }

  // OOF3D's flattenFlatOnBoundary: a flat element with a face on the box;
  // its opposite corner goes onto that face, and the elements that collapse
  // there go.
  void flatten_flat_on_boundary(Tet e, std::vector<Change>& out) {
    const Element t = w_.tet(e);
    int face = -1, side = -1;
    for (int f = 0; f < 4 && side < 0; ++f) {
      const std::array<Node, 3> nodes = {t[tetrahedron_faces[f][0]], t[tetrahedron_faces[f][1]], t[tetrahedron_faces[f][2]]};
      side = w_.outer_face(nodes);
      face = f;
    }
    if (side < 0) return;
    const Node n = t[opposite_corner_3[face]];
    const int axis = side / 2;
    const auto face_nodes = face_nodes_sorted(t, face);
    const auto& p = w_.point(n);
    using FT = typename W::FT;
    FT c[3] = {p.x(), p.y(), p.z()};
    c[axis] = w_.exact_coordinate(w_.point(face_nodes[0]), axis);
    const Point x(c[0], c[1], c[2]);
    if (!w_.can_move_to(n, x) || !inside_face(face_nodes, x)) return;
    Change change;
    w_.move_node(change, n, x);
    // The elements of n that lie on the side once n is there.
    const Point old = w_.point(n);
    w_.place(n, x);
    std::vector<Tet> collapsed;
    for (Tet y : w_.tets_of(n))
      if (on_one_side(w_.tet(y), side)) collapsed.push_back(y);
    w_.place(n, old);
    if (collapsed.empty()) return;
    for (Tet y : collapsed) {
      w_.remove_tet(change, y);
      // A segment in this element only is on a box edge: the node would go
      // onto that edge, and the interiority test failed to round-off.
      const Element& u = w_.tet(y);
      for (const auto& s : tetrahedron_edges)
        if (w_.segment_tets(u[s[0]], u[s[1]]).size() == 1) return;
    }
    out.push_back(std::move(change));
  }
  bool on_one_side(const Element& t, int side) const {
    for (Node m : t)
      if (!w_.on_side(w_.point(m), side)) return false;
    return true;
  }
  // OOF3D's CSkeletonFace::contains: strictly inside the triangle.
  bool inside_face(const std::array<Node, 3>& f, const Point& x) const {
    auto v = [](const Point& p) { return Vec3{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}; };
    const Vec3 a = v(w_.point(f[0])), b = v(w_.point(f[1])), c = v(w_.point(f[2])), q = v(x);
    const Vec3 normal = cross(b - a, c - a);
    const Vec3 r[3] = {a - q, b - q, c - q};
    int sign = 0;
    for (int i = 0; i < 3; ++i) {
      const double s = dot(cross(r[i], r[(i + 1) % 3]), normal);
      if (s == 0.0) return false;
      if (sign == 0) sign = s > 0 ? 1 : -1;
      if ((sign > 0 && s < 0) || (sign < 0 && s > 0)) return false;
    }
    return true;
  }

  W& w_;
  double acute_, obtuse_, small_solid_, large_solid_;
  std::vector<std::pair<int, int>> acute_angles_, obtuse_angles_;
  std::vector<int> small_solid_angles_, large_solid_angles_, small_dihedral_angles_, large_dihedral_angles_;
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_RATIONALIZE_3_CHANGES_H
