// phasemesh/internal/kuhn_bisection_3.h -- the worker of mesh_volume_3: a
// grid of boxes, each cut into the six Kuhn tetrahedra along its main
// diagonal, refined by Maubach's newest-vertex bisection where the
// homogeneity is worst (doc/mesh_volume_3.md). Not documented API.
//
// A tetrahedron is (x0, x1, x2, x3; k), k in {1, 2, 3} its tag; its
// refinement edge is x0 xk. Bisecting it at z, the midpoint of x0 xk, gives
// (x0, .., x_{k-1}, z, x_{k+1}, .., x3; k') and (x1, .., xk, z, x_{k+1}, ..,
// x3; k'), k' = k - 1, or 3 when k = 1 (Maubach 1995; Arnold, Mukherjee and
// Pouly 2000). A box's six tetrahedra (v, v + e_a, v + e_a + e_b, v + e_a +
// e_b + e_c; 3) over the permutations (a, b, c) share its main diagonal as
// refinement edge, and every tetrahedron made from them by bisection is
// similar to one of three (on cubes: dihedral angles 45-120 degrees).
// Conformity: a tetrahedron is bisected only together with every
// tetrahedron around its refinement edge, and only when that edge is the
// refinement edge of them all; the others are bisected first (the closure,
// which ends on Kuhn grids: Maubach's theorem).
#ifndef PHASEMESH_INTERNAL_KUHN_BISECTION_3_H
#define PHASEMESH_INTERNAL_KUHN_BISECTION_3_H

#include <phasemesh/category_volumes_3.h>
#include <phasemesh/energy_3.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/skeleton_3.h>

#include <CGAL/number_utils.h>
#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {

template <class K>
class Kuhn_bisection_3 {
public:
  using FT = typename K::FT;
  using Point = typename K::Point_3;
  using Node = std::uint32_t;

  /// The grid of cubes[0] x cubes[1] x cubes[2] boxes over `runs`' box.
  Kuhn_bisection_3(const Voxel_runs_3& runs, const std::array<std::size_t, 3>& cubes) : runs_(runs) {
    const auto& size = runs.physical_size();
    auto coordinate = [&](std::size_t i, int a) {
      if (i == 0) return FT(0);
      if (i == cubes[a]) return FT(size[a]);
      return FT(double(i)) * FT(size[a]) / FT(double(cubes[a]));
    };
    auto id = [&](std::size_t i, std::size_t j, std::size_t k) {
      return Node(i + (cubes[0] + 1) * (j + (cubes[1] + 1) * k));
    };
    for (std::size_t k = 0; k <= cubes[2]; ++k)
      for (std::size_t j = 0; j <= cubes[1]; ++j)
        for (std::size_t i = 0; i <= cubes[0]; ++i) add_node(Point(coordinate(i, 0), coordinate(j, 1), coordinate(k, 2)));
    static const int permutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (std::size_t k = 0; k < cubes[2]; ++k)
      for (std::size_t j = 0; j < cubes[1]; ++j)
        for (std::size_t i = 0; i < cubes[0]; ++i)
          for (const auto& p : permutations) {
            std::array<std::size_t, 3> c = {i, j, k};
            std::array<Node, 4> v;
            v[0] = id(c[0], c[1], c[2]);
            for (int s = 0; s < 3; ++s) {
              ++c[std::size_t(p[s])];
              v[std::size_t(s) + 1] = id(c[0], c[1], c[2]);
            }
            add_element(v, 3);
          }
    box_volume_ = size[0] * size[1] * size[2];
    made_.clear();
  }

  std::size_t number_of_elements() const { return alive_; }
  /// The running sum of V H over the elements (double).
  double weighted_homogeneity() const { return weighted_; }
  double box_volume() const { return box_volume_; }

  /// Bisects, worst (1 - H) V first, until the sum of V H reaches `goal` or
  /// no element with a longest edge of at least `min_edge` has an impurity;
  /// refuses (Invalid_parameter) to go beyond `max_elements`, and gives up
  /// (returns false) beyond `give_up_above` elements. `progress` is called
  /// every 4096 bisections with the number of elements.
  bool refine(double goal, double min_edge, std::size_t max_elements, std::size_t give_up_above,
              const std::function<void(std::size_t)>& progress) {
    using Entry = std::pair<double, std::uint32_t>;
    std::priority_queue<Entry> queue;
    for (std::uint32_t t = 0; t < elements_.size(); ++t)
      if (elements_[t].alive) queue.push({impurity(t), t});
    const double min_edge2 = min_edge * min_edge;
    std::size_t count = 0;
    while (weighted_ < goal && !queue.empty()) {
      const auto [e, t] = queue.top();
      queue.pop();
      if (!elements_[t].alive || !(e > 0)) continue;
      if (longest_edge2(t) < min_edge2) continue;
      if (alive_ > give_up_above) return false;
      if (alive_ > max_elements)
        throw Invalid_parameter("mesh_volume_3: more than " + std::to_string(max_elements) +
                                " tetrahedra would be needed (lower the homogeneity)");
      made_.clear();
      bisect(t, 0);
      for (std::uint32_t c : made_)
        if (elements_[c].alive) queue.push({impurity(c), c});
      if (++count % 4096 == 0 && progress) progress(alive_);
    }
    return true;
  }

  /// The sum of V H computed afresh (the running sum drifts by round-off).
  double recompute_weighted() {
    weighted_ = 0;
    for (const auto& t : elements_)
      if (t.alive) weighted_ += t.volume * t.homogeneity;
    return weighted_;
  }

  /// The skeleton: the elements positively oriented, their homogeneity,
  /// category and shape energy written, nodes numbered in order of creation.
  Skeleton_3<K> skeleton() const {
    std::vector<typename Skeleton_3<K>::Element> elements;
    std::vector<const Element*> kept;
    for (const auto& t : elements_)
      if (t.alive) {
        auto v = t.v;
        if (!t.positive) std::swap(v[0], v[1]);
        elements.push_back(v);
        kept.push_back(&t);
      }
    const auto& size = runs_.physical_size();
    Skeleton_3<K> s({FT(size[0]), FT(size[1]), FT(size[2])}, points_, std::move(elements));
    for (std::uint32_t e = 0; e < s.number_of_elements(); ++e) {
      s.set_homogeneity(e, kept[e]->homogeneity);
      s.set_category(e, kept[e]->category);
      const auto& t = s.element(e);
      s.set_shape_energy(e, Oof3d_shape_energy_3()(s.point(t[0]), s.point(t[1]), s.point(t[2]), s.point(t[3])));
    }
    return s;
  }

private:
  struct Element {
    std::array<Node, 4> v;
    int tag;
    bool alive, positive;
    int category;
    double homogeneity, volume;
  };

  Node add_node(const Point& p) {
    points_.push_back(p);
    elements_of_.emplace_back();
    return Node(points_.size() - 1);
  }

  void add_element(const std::array<Node, 4>& v, int tag) {
    Element t{v, tag, true, true, -1, 0, 0};
    const Point &a = points_[v[0]], &b = points_[v[1]], &c = points_[v[2]], &d = points_[v[3]];
    const FT volume = signed_volume_3(a, b, c, d);
    t.positive = volume > FT(0);
    const Element_homogeneity_3 h = t.positive ? homogeneity_3(runs_, a, b, c, d) : homogeneity_3(runs_, b, a, c, d);
    t.homogeneity = h.homogeneity;
    t.category = h.category;
    t.volume = std::abs(CGAL::to_double(volume));
    weighted_ += t.homogeneity * t.volume;
    elements_.push_back(t);
    ++alive_;
    const std::uint32_t id = std::uint32_t(elements_.size() - 1);
    for (Node n : v) elements_of_[n].push_back(id);
    made_.push_back(id);
  }

  void remove_element(std::uint32_t t) {
    elements_[t].alive = false;
    weighted_ -= elements_[t].homogeneity * elements_[t].volume;
    --alive_;
  }

  double impurity(std::uint32_t t) const { return (1 - elements_[t].homogeneity) * elements_[t].volume; }

  double longest_edge2(std::uint32_t t) const {
    double longest = 0;
    const auto& v = elements_[t].v;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        longest = std::max(longest, CGAL::to_double(CGAL::squared_distance(points_[v[std::size_t(a)]],
                                                                           points_[v[std::size_t(b)]])));
    return longest;
  }

  static std::uint64_t key(Node a, Node b) { return segment_key(a, b); }
  std::uint64_t refinement_edge(std::uint32_t t) const {
    return key(elements_[t].v[0], elements_[t].v[std::size_t(elements_[t].tag)]);
  }

  /// The live elements around the segment (a, b) (dropping dead entries of a's list).
  std::vector<std::uint32_t> around(Node a, Node b) {
    auto& list = elements_of_[a];
    list.erase(std::remove_if(list.begin(), list.end(), [&](std::uint32_t t) { return !elements_[t].alive; }),
               list.end());
    std::vector<std::uint32_t> result;
    for (std::uint32_t t : list) {
      const auto& v = elements_[t].v;
      if (v[0] == b || v[1] == b || v[2] == b || v[3] == b) result.push_back(t);
    }
    return result;
  }

  void bisect(std::uint32_t t, int depth) {
    if (depth > 1000) throw Invalid_skeleton("mesh_volume_3: the bisection closure does not end");
    const Node a = elements_[t].v[0], b = elements_[t].v[std::size_t(elements_[t].tag)];
    const std::uint64_t edge = key(a, b);
    // The closure: every element around the edge must have it as its
    // refinement edge; bisect the others first.
    for (bool again = true; again;) {
      again = false;
      for (std::uint32_t u : around(a, b))
        if (refinement_edge(u) != edge) {
          bisect(u, depth + 1);
          again = true;
          break;
        }
    }
    const Point &p = points_[a], &q = points_[b];
    const Node z = add_node(Point((p.x() + q.x()) / FT(2), (p.y() + q.y()) / FT(2), (p.z() + q.z()) / FT(2)));
    for (std::uint32_t u : around(a, b)) {
      const Element old = elements_[u];
      remove_element(u);
      const int k = old.tag;
      const auto& x = old.v;
      std::array<Node, 4> first = x, second{};
      first[std::size_t(k)] = z;
      std::size_t m = 0;
      for (int i = 1; i <= k; ++i) second[m++] = x[std::size_t(i)];
      second[m++] = z;
      for (int i = k + 1; i < 4; ++i) second[m++] = x[std::size_t(i)];
      const int tag = k > 1 ? k - 1 : 3;
      add_element(first, tag);
      add_element(second, tag);
    }
  }

  const Voxel_runs_3& runs_;
  std::vector<Point> points_;
  std::vector<std::vector<std::uint32_t>> elements_of_;
  std::vector<Element> elements_;
  std::vector<std::uint32_t> made_;
  std::size_t alive_ = 0;
  double weighted_ = 0, box_volume_ = 0;
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_KUHN_BISECTION_3_H
