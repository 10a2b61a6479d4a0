// phasemesh/refine_3.h -- Refine for tetrahedral skeletons (OOF3D's
// OOF.Skeleton.Modify(modifier=Refine(targets, criterion, alpha)),
// doc/method_3.md section 6).
//
// refine_3(skeleton, runs, np) bisects the marked segments of `skeleton`:
// 1. Marking. The targets mark segments (Refinement_targets_3): every edge
//    of the target elements that pass the criterion (all elements, the
//    selected ones, a group's, or those with homogeneity below a threshold),
//    the selected segments or a group's, or the three edges of the selected
//    faces or a group's, that pass the criterion (Refinement_criterion_3:
//    unconditionally, or a volume, length or area above a threshold in voxel,
//    physical or fractional units). An edge whose length is negligible
//    against the distance to its opposite edge in an element (or the other
//    way round, ratio 1e-12 squared) is never marked by that element.
// 2. Each element's signature is its marked local edges; OOF3D's rule table
//    for it (internal/refine_3/rule_tables_3.h) gives the alternatives, each a
//    set of children over the corners and the edge midpoints.
// 3. Elements are visited in OOF3D's order: the old elements in index order,
//    split into those whose signature can deadlock (three marked edges at a
//    node, four in a ring) and the others, the first list shuffled then the
//    second with one generator (OOF's glibc random() seeded by random_seed,
//    default 17, OOF3D's default), the first list first.
// 4. A visited element with marks gets a midpoint node on each of its six
//    edges, in edge order, unless the segment has one (the position is the
//    first end plus half the edge, in the first element's edge order). Of
//    its alternatives it keeps those whose diagonal on every face with two
//    marked edges agrees with a diagonal an earlier child already made there;
//    if none is left (only the deadlockable signatures), the deadlock
//    alternatives with an extra centre node. The alternative with the
//    smallest mean effective energy alpha (1 - H) + (1 - alpha) E of its
//    children (H exact from `runs`, E OOF3D's shape energy) wins, the first
//    on ties. An element without marks is copied.
// 5. Nodes no element uses (midpoints of unmarked edges) are removed, the
//    rest keep their order of creation; elements are numbered in visiting
//    order, children in the rule's order. So with the same seed the new
//    skeleton is OOF3D's, index for index.
// snap_refine_3(skeleton, runs, np) is OOF3D's Snap Refine: the same marks,
// rules, choice and visiting order, but a marked segment is divided at its
// transition point (segment_transition_point_3: where its voxel categories
// change, if they change exactly once) when that point is farther than
// min_distance largest voxel edges from both ends, and is dropped from the
// signatures otherwise; the new nodes are numbered as the old elements list
// their marked edges (element index order, edge order), before the shuffle.
//
// Groups and selections follow the elements: an element's children inherit
// its element groups and selection, a split segment's halves its segment
// groups and selection, a split face's parts its face groups and selection;
// nodes keep theirs. Pinned nodes stay pinned; the box's named boundaries are
// named again. Category and homogeneity of the new elements are written.
//
// Named parameters:
// - refinement_targets: Refinement_targets_3, default all elements;
// - refinement_criterion: Refinement_criterion_3, default unconditionally;
// - alpha: in [0, 1], default 0.3 (OOF3D's);
// - random_seed: unsigned int, default 17;
// - visitor: a Modifier_visitor (phasemesh/modifier_visitor.h), told
//   started, progress (once, when the new skeleton is built) and finished;
//   one that throws before finished leaves the skeleton as it was.
// Throws Invalid_parameter for a parameter out of range or a group that the
// skeleton does not have, leaving the skeleton untouched (the new skeleton is
// built aside and swapped in at the end: the strong guarantee).
#ifndef PHASEMESH_REFINE_3_H
#define PHASEMESH_REFINE_3_H

#include <phasemesh/category_volumes_3.h>
#include <phasemesh/energy_3.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/grid_skeleton_3.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/oof_random.h>
#include <phasemesh/internal/refine_3/rule_tables_3.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/skeleton_3.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace phasemesh {

/// The units of a refinement criterion's threshold (OOF3D's 'Voxel',
/// 'Physical', 'Fractional'): voxel sizes, physical lengths, or fractions of
/// the box's sides.
enum class Length_unit_3 { voxel, physical, fractional };

/// Which objects of a target may be refined (OOF3D's refinement criteria).
/// An object passes if its measure in `unit` is strictly above `threshold`:
/// the element's volume, the segment's length or the face's area.
struct Refinement_criterion_3 {
  enum class Kind { unconditional, minimum_volume, minimum_length, minimum_area };
  Kind kind = Kind::unconditional;
  double threshold = 0;
  Length_unit_3 unit = Length_unit_3::voxel;

  static Refinement_criterion_3 unconditionally() { return {}; }
  static Refinement_criterion_3 minimum_volume(double t, Length_unit_3 u) { return {Kind::minimum_volume, t, u}; }
  static Refinement_criterion_3 minimum_length(double t, Length_unit_3 u) { return {Kind::minimum_length, t, u}; }
  static Refinement_criterion_3 minimum_area(double t, Length_unit_3 u) { return {Kind::minimum_area, t, u}; }
};

/// What Refine marks (OOF3D's refinement targets).
struct Refinement_targets_3 {
  enum class Kind {
    all_elements,           ///< CheckAllElements
    selected_elements,      ///< CheckSelectedElements
    element_group,          ///< CheckElementsInGroup(group)
    heterogeneous_elements, ///< CheckHomogeneity(threshold): H < threshold
    selected_segments,      ///< CheckSelectedEdges
    segment_group,          ///< CheckSegmentsInGroup(group)
    selected_faces,         ///< CheckSelectedFaces
    face_group,             ///< CheckFacesInGroup(group)
    heterogeneous_segments  ///< CheckHeterogeneousEdges(threshold, choose_from): segment H < threshold
  };
  /// Where CheckHeterogeneousEdges looks: every segment, the selected
  /// segments, or the segments of the selected elements.
  enum class Segments { all, selected_segments, selected_elements };
  Kind kind = Kind::all_elements;
  double threshold = 0.9;
  std::string group;
  Segments from = Segments::all;

  static Refinement_targets_3 all_elements() { return {}; }
  static Refinement_targets_3 selected_elements() { return {Kind::selected_elements, 0.9, {}}; }
  static Refinement_targets_3 element_group(std::string g) { return {Kind::element_group, 0.9, std::move(g)}; }
  static Refinement_targets_3 heterogeneous_elements(double t) { return {Kind::heterogeneous_elements, t, {}}; }
  static Refinement_targets_3 selected_segments() { return {Kind::selected_segments, 0.9, {}}; }
  static Refinement_targets_3 segment_group(std::string g) { return {Kind::segment_group, 0.9, std::move(g)}; }
  static Refinement_targets_3 selected_faces() { return {Kind::selected_faces, 0.9, {}}; }
  static Refinement_targets_3 face_group(std::string g) { return {Kind::face_group, 0.9, std::move(g)}; }
  static Refinement_targets_3 heterogeneous_segments(double t, Segments from = Segments::all) {
    return {Kind::heterogeneous_segments, t, {}, from};
  }
};

/// What refine_3 did.
struct Refine_3_report {
  std::size_t marked_segments = 0;
  std::size_t refined_elements = 0;
  std::size_t deadlocks = 0;
  std::size_t nodes_before = 0, nodes_after = 0;
  std::size_t elements_before = 0, elements_after = 0;
};

namespace internal {

struct Refine_3_reads : Reads<internal_np::refinement_targets_t, internal_np::refinement_criterion_t,
                              internal_np::alpha_t, CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};
struct Snap_refine_3_reads : Reads<internal_np::refinement_targets_t, internal_np::refinement_criterion_t,
                                   internal_np::alpha_t, CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t,
                                   internal_np::min_distance_t> {};

inline std::array<std::uint32_t, 3> sorted_face(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  std::array<std::uint32_t, 3> f = {a, b, c};
  std::sort(f.begin(), f.end());
  return f;
}

struct Face_hash {
  std::size_t operator()(const std::array<std::uint32_t, 3>& f) const {
    return std::hash<std::uint64_t>()((std::uint64_t(f[0]) << 42) ^ (std::uint64_t(f[1]) << 21) ^ f[2]);
  }
};

template <class K>
class Refine_3_worker {
public:
  using FT = typename K::FT;
  using Point = typename K::Point_3;
  using Node = std::uint32_t;

  /// With `snap_distance` >= 0 the worker is Snap Refine: marked segments
  /// are divided at their transition point, if it is farther than
  /// snap_distance from both ends, and dropped otherwise.
  Refine_3_worker(const Skeleton_3<K>& skeleton, const Voxel_runs_3& runs, const Refinement_targets_3& targets,
                  const Refinement_criterion_3& criterion, double alpha, unsigned int seed, double snap_distance = -1)
    : old_(skeleton), runs_(runs), targets_(targets), criterion_(criterion), alpha_(alpha), seed_(seed),
      snap_distance_(snap_distance) {
    const auto& size = runs.physical_size();
    for (int a = 0; a < 3; ++a) {
      voxel_[a] = size[a] / double(a == 0 ? runs.width() : a == 1 ? runs.height() : runs.depth());
      box_[a] = CGAL::to_double(skeleton.size()[a]);
    }
  }

  Skeleton_3<K> run(Refine_3_report& report) {
    report.nodes_before = old_.number_of_nodes();
    report.elements_before = old_.number_of_elements();
    mark();
    report.marked_segments = marks_.size();
    // Signatures and the visiting order.
    const std::size_t n = old_.number_of_elements();
    std::vector<std::uint8_t> signature(n, 0);
    std::vector<std::uint32_t> deadlockable, others;
    for (std::uint32_t e = 0; e < n; ++e) {
      const auto& t = old_.element(e);
      for (int k = 0; k < 6; ++k)
        if (marks_.count(segment_key(t[tetrahedron_edges[k][0]], t[tetrahedron_edges[k][1]])))
          signature[e] = std::uint8_t(signature[e] | (1 << k));
    }
    // New nodes: the old ones first, then in order of creation.
    points_.reserve(old_.number_of_nodes());
    for (Node v = 0; v < old_.number_of_nodes(); ++v) points_.push_back(old_.point(v));
    if (snap_distance_ >= 0) snap(signature);
    for (std::uint32_t e = 0; e < n; ++e)
      (rule_3_signatures[signature[e]].deadlockable ? deadlockable : others).push_back(e);
    Oof_random random(seed_);
    random.shuffle(deadlockable);
    random.shuffle(others);
    deadlockable.insert(deadlockable.end(), others.begin(), others.end());
    for (std::uint32_t e : deadlockable) {
      const auto& t = old_.element(e);
      const std::uint8_t sig = signature[e];
      if (sig == 0) {
        accept(e, {t});
        continue;
      }
      ++report.refined_elements;
      std::array<Node, 11> node{};
      for (int c = 0; c < 4; ++c) node[c] = t[c];
      for (int k = 0; k < 6; ++k) {
        const Node a = t[tetrahedron_edges[k][0]], b = t[tetrahedron_edges[k][1]];
        // Snap Refine's nodes exist already (on the marked edges only).
        node[4 + k] = snap_distance_ >= 0 ? (sig >> k & 1 ? midpoints_.at(segment_key(a, b)) : Node(-1)) : midpoint(a, b);
      }
      const Rule_3_signature& rule = rule_3_signatures[sig];
      std::vector<const Rule_3_alternative*> fitting;
      for (int deadlock = 0; deadlock < 2 && fitting.empty(); ++deadlock)
        for (int a = 0; a < rule.count; ++a) {
          const Rule_3_alternative& alt = rule_3_alternatives[rule.first + a];
          if (alt.deadlock != (deadlock == 1)) continue;
          bool fits = true;
          for (int d = 0; d < alt.diagonals && fits; ++d) {
            const Rule_3_diagonal& g = rule_3_diagonals[alt.first_diagonal + d];
            if (existing_.count(segment_key(node[g.excludes[0]], node[g.excludes[1]]))) fits = false;
          }
          if (fits) fitting.push_back(&alt);
        }
      if (fitting.empty()) throw Invalid_skeleton("refine_3: no rule fits element " + std::to_string(e));
      if (fitting.front()->deadlock) {
        ++report.deadlocks;
        node[10] = centre(t, sig, node);
      }
      // A parent in one category has children in that category alone (H = 1
      // exactly): their homogeneity need not be measured.
      const Element_homogeneity_3 parent = old_homogeneity(e);
      const bool uniform = parent.homogeneity == 1.0 && parent.category >= 0;
      const Rule_3_alternative* best = nullptr;
      double best_energy = 0;
      for (const Rule_3_alternative* alt : fitting) {
        double sum = 0;
        for (int c = 0; c < alt->children; ++c) {
          const auto& l = rule_3_children[alt->first_child + c];
          sum += energy(points_[node[l[0]]], points_[node[l[1]]], points_[node[l[2]]], points_[node[l[3]]],
                        uniform ? &parent : nullptr);
        }
        const double mean = sum / alt->children;
        if (!best || mean < best_energy) {
          best = alt;
          best_energy = mean;
        }
      }
      std::vector<std::array<Node, 4>> children;
      std::vector<std::array<std::uint8_t, 4>> labels;
      for (int c = 0; c < best->children; ++c) {
        const auto& l = rule_3_children[best->first_child + c];
        children.push_back({node[l[0]], node[l[1]], node[l[2]], node[l[3]]});
        labels.push_back({l[0], l[1], l[2], l[3]});
      }
      accept(e, children, &labels, uniform ? &parent : nullptr);
    }
    return build(report);
  }

private:
  // ---- Snap Refine's nodes: the old elements in index order, each marked
  // edge in edge order; an edge whose transition point is missing or too
  // close to an end is dropped from every signature.
  void snap(std::vector<std::uint8_t>& signature) {
    const double d2 = snap_distance_ * snap_distance_;
    std::unordered_set<std::uint64_t> dropped;
    for (std::uint32_t e = 0; e < old_.number_of_elements(); ++e) {
      const auto& t = old_.element(e);
      for (int k = 0; k < 6; ++k) {
        if (!(signature[e] >> k & 1)) continue;
        const Node a = t[tetrahedron_edges[k][0]], b = t[tetrahedron_edges[k][1]];
        const std::uint64_t key = segment_key(a, b);
        if (midpoints_.count(key)) continue;
        if (dropped.count(key)) {
          signature[e] = std::uint8_t(signature[e] & ~(1 << k));
          continue;
        }
        const auto point = segment_transition_point_3(runs_, old_.point(a), old_.point(b));
        auto far = [&](Node end) {
          const Point& p = old_.point(end);
          const double dx = CGAL::to_double(point->x() - p.x()), dy = CGAL::to_double(point->y() - p.y()),
                       dz = CGAL::to_double(point->z() - p.z());
          return dx * dx + dy * dy + dz * dz > d2;
        };
        if (point && far(a) && far(b)) {
          points_.push_back(*point);
          midpoints_.emplace(key, Node(points_.size() - 1));
        } else {
          dropped.insert(key);
          signature[e] = std::uint8_t(signature[e] & ~(1 << k));
        }
      }
    }
    // An element seen before a later one dropped a shared edge loses it too.
    for (std::uint32_t e = 0; e < old_.number_of_elements(); ++e) {
      const auto& t = old_.element(e);
      for (int k = 0; k < 6; ++k)
        if ((signature[e] >> k & 1) && dropped.count(segment_key(t[tetrahedron_edges[k][0]], t[tetrahedron_edges[k][1]])))
          signature[e] = std::uint8_t(signature[e] & ~(1 << k));
    }
  }

  // ---- marking
  double scaled_length(Node a, Node b) const {
    const Point &p = old_.point(a), &q = old_.point(b);
    const double d[3] = {CGAL::to_double(q.x() - p.x()), CGAL::to_double(q.y() - p.y()), CGAL::to_double(q.z() - p.z())};
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      const double x = d[i] / unit_scale(i);
      s += x * x;
    }
    return std::sqrt(s);
  }
  double unit_scale(int axis) const {
    switch (criterion_.unit) {
    case Length_unit_3::voxel: return voxel_[axis];
    case Length_unit_3::fractional: return box_[axis];
    default: return 1.0;
    }
  }
  bool element_passes(std::uint32_t e) const {
    if (criterion_.kind == Refinement_criterion_3::Kind::unconditional) return true;
    if (criterion_.kind != Refinement_criterion_3::Kind::minimum_volume) return true;
    const auto& t = old_.element(e);
    double v = CGAL::to_double(signed_volume_3(old_.point(t[0]), old_.point(t[1]), old_.point(t[2]), old_.point(t[3])));
    v /= unit_scale(0) * unit_scale(1) * unit_scale(2);
    return v > criterion_.threshold;
  }
  bool segment_passes(Node a, Node b) const {
    if (criterion_.kind != Refinement_criterion_3::Kind::minimum_length) return true;
    return scaled_length(a, b) > criterion_.threshold;
  }
  bool face_passes(Node a, Node b, Node c) const {
    if (criterion_.kind != Refinement_criterion_3::Kind::minimum_area) return true;
    auto scaled = [&](Node n) {
      const Point& p = old_.point(n);
      return Vec3{CGAL::to_double(p.x()) / unit_scale(0), CGAL::to_double(p.y()) / unit_scale(1),
                  CGAL::to_double(p.z()) / unit_scale(2)};
    };
    const Vec3 n = cross(scaled(b) - scaled(a), scaled(c) - scaled(a));
    return 0.5 * std::sqrt(dot(n, n)) > criterion_.threshold;
  }
  // Whether local edge k of the element with corners p is too short (or too
  // long) to mark.
  static bool unmarkable(const std::array<Vec3, 4>& p, int k) {
    static constexpr int opposite[6] = {5, 3, 4, 1, 2, 0};
    auto mid = [&](int edge) {
      const Vec3 &a = p[tetrahedron_edges[edge][0]], &b = p[tetrahedron_edges[edge][1]];
      return Vec3{(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2};
    };
    const Vec3 edge = p[tetrahedron_edges[k][1]] - p[tetrahedron_edges[k][0]];
    const Vec3 gap = mid(opposite[k]) - mid(k);
    const double l2 = dot(edge, edge), d2 = dot(gap, gap);
    return l2 < 1e-12 * d2 || d2 < 1e-12 * l2;
  }
  void mark_element(std::uint32_t e) {
    if (!element_passes(e)) return;
    const auto& t = old_.element(e);
    const auto p = tetrahedron_doubles(old_.point(t[0]), old_.point(t[1]), old_.point(t[2]), old_.point(t[3]));
    for (int k = 0; k < 6; ++k)
      if (!unmarkable(p, k)) marks_.insert(segment_key(t[tetrahedron_edges[k][0]], t[tetrahedron_edges[k][1]]));
  }
  // The homogeneity of old element e, measured once (by the heterogeneous
  // target, or when the element is refined).
  const Element_homogeneity_3& old_homogeneity(std::uint32_t e) {
    if (old_homogeneity_.empty()) old_homogeneity_.assign(old_.number_of_elements(), {0.0, unknown_category});
    Element_homogeneity_3& h = old_homogeneity_[e];
    if (h.category == unknown_category) {
      const auto& t = old_.element(e);
      h = homogeneity_3(runs_, old_.point(t[0]), old_.point(t[1]), old_.point(t[2]), old_.point(t[3]));
    }
    return h;
  }
  void mark_segment(Node a, Node b) {
    if (segment_passes(a, b)) marks_.insert(segment_key(a, b));
  }
  void mark_face(Node a, Node b, Node c) {
    if (!face_passes(a, b, c)) return;
    marks_.insert(segment_key(a, b));
    marks_.insert(segment_key(b, c));
    marks_.insert(segment_key(c, a));
  }
  void mark() {
    using Kind = Refinement_targets_3::Kind;
    const Skeleton_3_groups& g = old_.groups();
    switch (targets_.kind) {
    case Kind::all_elements:
      for (std::uint32_t e = 0; e < old_.number_of_elements(); ++e) mark_element(e);
      break;
    case Kind::selected_elements:
      for (std::uint32_t e : g.selected_elements) mark_element(e);
      break;
    case Kind::element_group:
      for (std::uint32_t e : g.element_groups.at(targets_.group)) mark_element(e);
      break;
    case Kind::heterogeneous_elements:
      for (std::uint32_t e = 0; e < old_.number_of_elements(); ++e)
        if (old_homogeneity(e).homogeneity < targets_.threshold) mark_element(e);
      break;
    case Kind::selected_segments:
      for (const auto& s : g.selected_segments) mark_segment(s[0], s[1]);
      break;
    case Kind::segment_group:
      for (const auto& s : g.segment_groups.at(targets_.group)) mark_segment(s[0], s[1]);
      break;
    case Kind::selected_faces:
      for (const auto& f : g.selected_faces) mark_face(f[0], f[1], f[2]);
      break;
    case Kind::face_group:
      for (const auto& f : g.face_groups.at(targets_.group)) mark_face(f[0], f[1], f[2]);
      break;
    case Kind::heterogeneous_segments: {
      std::vector<Skeleton_3_groups::Segment> candidates;
      if (targets_.from == Refinement_targets_3::Segments::selected_segments) {
        candidates = g.selected_segments;
      } else {
        std::unordered_set<std::uint64_t> seen;
        auto add = [&](std::uint32_t e) {
          const auto& t = old_.element(e);
          for (const auto& k : tetrahedron_edges)
            if (seen.insert(segment_key(t[k[0]], t[k[1]])).second) candidates.push_back({t[k[0]], t[k[1]]});
        };
        if (targets_.from == Refinement_targets_3::Segments::all)
          for (std::uint32_t e = 0; e < old_.number_of_elements(); ++e) add(e);
        else
          for (std::uint32_t e : g.selected_elements) add(e);
      }
      for (const auto& sg : candidates)
        if (segment_homogeneity_3(runs_, old_.point(sg[0]), old_.point(sg[1])) < targets_.threshold)
          mark_segment(sg[0], sg[1]);
      break;
    }
    }
  }

  // ---- building
  Node midpoint(Node a, Node b) {
    const std::uint64_t key = segment_key(a, b);
    const auto found = midpoints_.find(key);
    if (found != midpoints_.end()) return found->second;
    const Point &p = points_[a], &q = points_[b];
    const FT two(2);
    points_.emplace_back(p.x() + (q.x() - p.x()) / two, p.y() + (q.y() - p.y()) / two, p.z() + (q.z() - p.z()) / two);
    const Node m = Node(points_.size() - 1);
    midpoints_.emplace(key, m);
    return m;
  }
  Node centre(const std::array<Node, 4>& t, std::uint8_t sig, const std::array<Node, 11>& node) {
    FT x(0), y(0), z(0);
    int count = 0;
    auto add = [&](Node n) {
      x += points_[n].x();
      y += points_[n].y();
      z += points_[n].z();
      ++count;
    };
    if (rule_3_signatures[sig].family == 1) {
      // Three marked edges at one node: the three far corners and the three midpoints.
      int common = -1;
      for (int c = 0; c < 4 && common < 0; ++c) {
        int at = 0;
        for (int k = 0; k < 6; ++k)
          if ((sig >> k & 1) && (tetrahedron_edges[k][0] == c || tetrahedron_edges[k][1] == c)) ++at;
        if (at == 3) common = c;
      }
      for (int c = 0; c < 4; ++c)
        if (c != common) add(t[c]);
      for (int k = 0; k < 6; ++k)
        if (sig >> k & 1) add(node[4 + k]);
    } else {
      for (int c = 0; c < 4; ++c) add(t[c]);
    }
    const FT n(count);
    points_.emplace_back(x / n, y / n, z / n);
    return Node(points_.size() - 1);
  }
  double energy(const Point& a, const Point& b, const Point& c, const Point& d,
                const Element_homogeneity_3* uniform_parent) const {
    Element_homogeneity_3 h;
    if (uniform_parent && !is_illegal_tetrahedron(a, b, c, d)) h = *uniform_parent;
    else h = homogeneity_3(runs_, a, b, c, d);
    return effective_energy_3(alpha_, h.homogeneity, Oof3d_shape_energy_3()(a, b, c, d));
  }
  void accept(std::uint32_t parent, const std::vector<std::array<Node, 4>>& children,
              const std::vector<std::array<std::uint8_t, 4>>* labels = nullptr,
              const Element_homogeneity_3* uniform_parent = nullptr) {
    for (std::size_t c = 0; c < children.size(); ++c) {
      const auto& t = children[c];
      for (const auto& k : tetrahedron_edges) existing_.insert(segment_key(t[k[0]], t[k[1]]));
      elements_.push_back(t);
      parent_.push_back(parent);
      child_labels_.push_back(labels ? (*labels)[c] : std::array<std::uint8_t, 4>{0, 1, 2, 3});
      known_.push_back(uniform_parent && !is_illegal_tetrahedron(points_[t[0]], points_[t[1]], points_[t[2]], points_[t[3]])
                           ? *uniform_parent
                           : Element_homogeneity_3{0.0, unknown_category});
    }
  }

  Skeleton_3<K> build(Refine_3_report& report) {
    // Remove the nodes no element uses; the others keep their order.
    std::vector<Node> renumber(points_.size(), Node(-1));
    for (const auto& t : elements_)
      for (Node v : t) renumber[v] = 0;
    std::vector<Point> points;
    for (Node v = 0; v < points_.size(); ++v)
      if (renumber[v] == 0) {
        renumber[v] = Node(points.size());
        points.push_back(points_[v]);
      }
    for (auto& t : elements_)
      for (Node& v : t) v = renumber[v];
    Skeleton_3<K> result(old_.size(), std::move(points), elements_);
    for (Node v = 0; v < old_.number_of_nodes(); ++v)
      if (old_.pinned(v)) result.set_pinned(renumber[v], true);
    carry_groups(result, renumber);
    name_box_boundaries(result);
    for (std::uint32_t e = 0; e < result.number_of_elements(); ++e) {
      Element_homogeneity_3 h = known_[e];
      if (h.category == unknown_category) {
        const auto& t = result.element(e);
        h = homogeneity_3(runs_, result.point(t[0]), result.point(t[1]), result.point(t[2]), result.point(t[3]));
      }
      result.set_homogeneity(e, h.homogeneity);
      result.set_category(e, h.category);
    }
    report.nodes_after = result.number_of_nodes();
    report.elements_after = result.number_of_elements();
    return result;
  }

  void carry_groups(Skeleton_3<K>& result, const std::vector<Node>& renumber) const {
    const Skeleton_3_groups& g = old_.groups();
    Skeleton_3_groups& out = result.groups();
    out = Skeleton_3_groups();
    // Elements: the children of each old element.
    std::vector<std::vector<std::uint32_t>> children_of(old_.number_of_elements());
    for (std::uint32_t e = 0; e < parent_.size(); ++e) children_of[parent_[e]].push_back(e);
    auto elements = [&](const std::vector<std::uint32_t>& old) {
      std::vector<std::uint32_t> now;
      for (std::uint32_t e : old) now.insert(now.end(), children_of[e].begin(), children_of[e].end());
      std::sort(now.begin(), now.end());
      return now;
    };
    out.selected_elements = elements(g.selected_elements);
    for (const auto& [name, members] : g.element_groups) out.element_groups[name] = elements(members);
    // Nodes keep their indices (every old node is used).
    out.selected_nodes = g.selected_nodes;
    out.node_groups = g.node_groups;
    // Segments: the halves of a split segment.
    auto segments = [&](const std::vector<Skeleton_3_groups::Segment>& old) {
      std::vector<Skeleton_3_groups::Segment> now;
      for (const auto& s : old) {
        const auto m = midpoints_.find(segment_key(s[0], s[1]));
        if (m != midpoints_.end() && renumber[m->second] != Node(-1)) {
          now.push_back({renumber[s[0]], renumber[m->second]});
          now.push_back({renumber[m->second], renumber[s[1]]});
        } else {
          now.push_back({renumber[s[0]], renumber[s[1]]});
        }
      }
      return now;
    };
    out.selected_segments = segments(g.selected_segments);
    for (const auto& [name, members] : g.segment_groups) out.segment_groups[name] = segments(members);
    // Faces: the children's faces that lie in a split face.
    std::unordered_map<std::array<std::uint32_t, 3>, std::vector<Skeleton_3_groups::Face>, Face_hash> parts;
    bool any_face = !g.selected_faces.empty() || !g.face_groups.empty();
    if (any_face) {
      for (std::uint32_t e = 0; e < elements_.size(); ++e) {
        const auto& parent = old_.element(parent_[e]);
        const auto& l = child_labels_[e];
        for (const auto& f : tetrahedron_faces) {
          const std::uint8_t a = l[f[0]], b = l[f[1]], c = l[f[2]];
          for (int pf = 0; pf < 4; ++pf) {
            if (!on_parent_face(a, pf) || !on_parent_face(b, pf) || !on_parent_face(c, pf)) continue;
            const auto& q = tetrahedron_faces[pf];
            const auto key = sorted_face(parent[q[0]], parent[q[1]], parent[q[2]]);
            const auto& t = elements_[e];
            auto& list = parts[key];
            const Skeleton_3_groups::Face face = {t[f[0]], t[f[1]], t[f[2]]};
            const auto sorted = sorted_face(face[0], face[1], face[2]);
            bool seen = false;
            for (const auto& x : list) seen = seen || sorted_face(x[0], x[1], x[2]) == sorted;
            if (!seen) list.push_back(face);
          }
        }
      }
    }
    auto faces = [&](const std::vector<Skeleton_3_groups::Face>& old) {
      std::vector<Skeleton_3_groups::Face> now;
      for (const auto& f : old) {
        const auto found = parts.find(sorted_face(f[0], f[1], f[2]));
        if (found == parts.end()) now.push_back({renumber[f[0]], renumber[f[1]], renumber[f[2]]});
        else now.insert(now.end(), found->second.begin(), found->second.end());
      }
      return now;
    };
    out.selected_faces = faces(g.selected_faces);
    for (const auto& [name, members] : g.face_groups) out.face_groups[name] = faces(members);
  }

  // Whether label l (corner, midpoint) lies on local face f of its parent.
  static bool on_parent_face(std::uint8_t l, int f) {
    const auto& q = tetrahedron_faces[f];
    auto corner_on = [&](int c) { return c == q[0] || c == q[1] || c == q[2]; };
    if (l < 4) return corner_on(l);
    if (l < 10) return corner_on(tetrahedron_edges[l - 4][0]) && corner_on(tetrahedron_edges[l - 4][1]);
    return false;
  }

  const Skeleton_3<K>& old_;
  const Voxel_runs_3& runs_;
  Refinement_targets_3 targets_;
  Refinement_criterion_3 criterion_;
  double alpha_;
  unsigned int seed_;
  double snap_distance_;
  double voxel_[3], box_[3];
  std::unordered_set<std::uint64_t> marks_, existing_;
  std::unordered_map<std::uint64_t, Node> midpoints_;
  std::vector<Point> points_;
  std::vector<std::array<Node, 4>> elements_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::array<std::uint8_t, 4>> child_labels_;
  // The homogeneity of children of a parent in one category (H = 1, its
  // category), unknown_category for the others.
  static constexpr int unknown_category = -2;
  std::vector<Element_homogeneity_3> known_;
  std::vector<Element_homogeneity_3> old_homogeneity_; // measured lazily

};

} // namespace internal

namespace internal {

template <class K, class NamedParameters>
Refine_3_report refine_3_worker(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs, const NamedParameters& np,
                                double snap_distance) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const Refinement_targets_3 targets =
      choose_parameter(get_parameter(np, internal_np::refinement_targets), Refinement_targets_3());
  const Refinement_criterion_3 criterion =
      choose_parameter(get_parameter(np, internal_np::refinement_criterion), Refinement_criterion_3());
  const double alpha = choose_parameter(get_parameter(np, internal_np::alpha), 0.3);
  const unsigned int seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 17u);
  if (!(alpha >= 0 && alpha <= 1)) throw Invalid_parameter("alpha must be in [0, 1]");
  if (!std::isfinite(targets.threshold) || !std::isfinite(criterion.threshold))
    throw Invalid_parameter("a refinement threshold must be a finite number");
  using Kind = Refinement_targets_3::Kind;
  const Skeleton_3_groups& g = skeleton.groups();
  if ((targets.kind == Kind::element_group && !g.element_groups.count(targets.group)) ||
      (targets.kind == Kind::segment_group && !g.segment_groups.count(targets.group)) ||
      (targets.kind == Kind::face_group && !g.face_groups.count(targets.group)))
    throw Invalid_parameter("the skeleton has no group named \"" + targets.group + "\" of that kind");
  if (runs.width() == 0) throw Invalid_parameter("refine_3 needs the skeleton's volume");
  const char* name = snap_distance >= 0 ? "snap_refine_3" : "refine_3";
  auto visitor = visitor_of(np);
  unwrap_visitor(visitor).started(name);
  Refine_3_report report;
  Refine_3_worker<K> worker(skeleton, runs, targets, criterion, alpha, seed, snap_distance);
  Skeleton_3<K> refined = worker.run(report);
  unwrap_visitor(visitor).progress(name, 1, 1);
  skeleton.swap(refined);
  unwrap_visitor(visitor).finished(name);
  return report;
}

} // namespace internal

/// Refines `skeleton` as OOF3D's Refine does (see the file comment).
template <class K, class NamedParameters = parameters::Default_named_parameters>
Refine_3_report refine_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                         const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Refine_3_reads>(np);
  return internal::refine_3_worker(skeleton, runs, np, -1.0);
}

/// Refines `skeleton` as OOF3D's Snap Refine does (see the file comment):
/// marked segments are divided at their transition point instead of their
/// midpoint. Named parameters: those of refine_3, and min_distance (double,
/// default 1, OOF3D's) in units of the volume's largest voxel edge.
template <class K, class NamedParameters = parameters::Default_named_parameters>
Refine_3_report snap_refine_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                              const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Snap_refine_3_reads>(np);
  const double min_distance =
      parameters::choose_parameter(parameters::get_parameter(np, internal_np::min_distance), 1.0);
  if (!(min_distance >= 0) || !std::isfinite(min_distance))
    throw Invalid_parameter("min_distance must be a finite number >= 0");
  const auto& size = runs.physical_size();
  const double voxel = std::max({size[0] / double(runs.width()), size[1] / double(runs.height()),
                                 size[2] / double(runs.depth())});
  return internal::refine_3_worker(skeleton, runs, np, min_distance * voxel);
}

} // namespace phasemesh

#endif // PHASEMESH_REFINE_3_H
