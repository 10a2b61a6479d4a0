// phasemesh/internal/node_mover.h -- what every node mover shares: trial node
// moves measured against a per-element cache of homogeneity and shape energy,
// the acceptance criterion, targets and iteration control. Not documented API.
//
// A trial change is a set of node moves. It is evaluated by moving the nodes,
// measuring the elements around them, and moving them back; only those
// elements are measured, and the measurements are kept so that committing the
// change costs nothing more. Moves keep a node's fixed coordinates (OOF2's
// moveTo); pinned nodes and corners are never moved. Under Average Energy at
// temperature 0 (where only deltaE < 0 matters), a one-node move is refused
// without measuring its areas when a lower bound of the energy after it
// already exceeds the energy before (energy_after_lower_bound): the same
// decisions, fewer area computations.
//
// Homogeneity is measured with internal::measured_homogeneity
// (phasemesh/category_areas.h): under an exact kernel the areas are filtered
// in doubles and computed exactly only when the dominant category would be
// in doubt, so the category is exact and H within a few units in the last
// place of the exact H's double (energies are doubles anyway).
#ifndef PHASEMESH_INTERNAL_NODE_MOVER_H
#define PHASEMESH_INTERNAL_NODE_MOVER_H

#include <phasemesh/acceptance_criteria.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/energy.h>
#include <phasemesh/homogeneity.h>
#include <phasemesh/internal/element_points.h>
#include <phasemesh/internal/exact_number.h>
#include <phasemesh/internal/random.h>
#include <phasemesh/legality.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/node_targets.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/number_utils.h>

#include <boost/container/small_vector.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {

template <class Mesh, class GeomTraits>
class Node_mover {
public:
  using Vertex = typename Mesh::Vertex_index;
  using Face = typename Mesh::Face_index;
  using Point = typename Mesh::Point;
  using FT = typename GeomTraits::FT;
  using Moves = std::vector<std::pair<Vertex, Point>>;
  /// The elements or the neighbours around a node: in place up to 8 (a
  /// skeleton's nodes rarely have more), so that a trial allocates nothing.
  using Faces = boost::container::small_vector<Face, 8>;
  using Vertices = boost::container::small_vector<Vertex, 8>;

  struct Measure {
    bool valid = false;
    bool adopted = false; ///< from the face maps (adopt_stored_homogeneity), not computed here
    bool illegal = false;
    double homogeneity = 0;
    int category = -1;
    double shape = 0;
  };

  Node_mover(Mesh& mesh, const Category_runs& runs, const GeomTraits& gt,
             const Acceptance_criterion& criterion)
    : mesh_(mesh), runs_(runs), gt_(gt), criterion_(criterion), pinned_(pinned_map(mesh)),
      mobility_(mobility_map(mesh)) {
    criterion.check();
    check_mesh_fits_domain(mesh, runs.domain());
    periodic_ = periodicity(mesh);
    cache_.resize(mesh.num_faces() + mesh.number_of_removed_faces());
  }

  Mesh& mesh() { return mesh_; }
  const Category_runs& runs() const { return runs_; }
  const GeomTraits& traits() const { return gt_; }
  const Acceptance_criterion& criterion() const { return criterion_; }

  /// Not pinned and not a corner; on a periodic skeleton
  /// (phasemesh/periodicity.h), a node of a periodic side only if the
  /// partners move too (move_partners).
  bool movable(Vertex v) const {
    if (get(pinned_, v) || get(mobility_, v) == Mobility::fixed) return false;
    if (!on_periodic_side(v)) return true;
    if (!move_partners_) return false;
    const Vertex u = std::size_t(v) < partner_.size() ? partner_[std::size_t(v)] : Vertex();
    return u != Vertex() && !get(pinned_, u); // pinning a node pins its partner
  }
  bool on_periodic_side(Vertex v) const {
    return periodic_ != Periodicity::none && internal::on_periodic_side(mesh_.point(v), runs_.domain(), periodic_);
  }
  /// Whether moving v to p would put a node on a periodic side that has no
  /// partner there (a node off the sides may not move onto one).
  bool lands_on_periodic_side(Vertex v, const Point& p) const {
    return periodic_ != Periodicity::none && !on_periodic_side(v) &&
           internal::on_periodic_side(p, runs_.domain(), periodic_);
  }

  /// From now on a node of a periodic side moves with its partner, by the
  /// same displacement along the side (OOF2's periodic moves): evaluate()
  /// measures the elements around both, commit() moves both. For the node
  /// movers, which keep the topology; the partners are found once, here.
  void move_partners(bool on) {
    move_partners_ = on && periodic_ != Periodicity::none;
    if (!move_partners_) return;
    partner_.assign(mesh_.num_vertices() + mesh_.number_of_removed_vertices(), Vertex());
    // the corners do not move: only the side nodes' pairs (one each)
    for (const auto& [a, b] : partner_pairs(mesh_, runs_.domain()))
      if (get(mobility_, a) != Mobility::fixed && get(mobility_, b) != Mobility::fixed) {
        partner_[std::size_t(a)] = b;
        partner_[std::size_t(b)] = a;
      }
  }

  /// The partner that moves with v (move_partners), or a null vertex.
  Vertex partner_of(Vertex v) const {
    return move_partners_ && std::size_t(v) < partner_.size() ? partner_[std::size_t(v)] : Vertex();
  }

  /// `moves` with each moved side node's partner moved alike (when
  /// move_partners is on). A trial that moves a node and its partner to
  /// places that are not each other's image (Snap Nodes on an element that
  /// spans the domain) is not `consistent`; the partner then follows the
  /// first of the two.
  Moves with_partners(const Moves& moves, bool* consistent = nullptr) const {
    if (consistent) *consistent = true;
    if (!move_partners_) return moves;
    Moves all = moves;
    for (std::size_t k = 0; k < all.size(); ++k) {
      const auto [v, p] = all[k];
      if (std::size_t(v) >= partner_.size()) continue;
      const Vertex u = partner_[std::size_t(v)];
      if (u == Vertex()) continue;
      const Point& q = mesh_.point(u);
      const bool vertical = mesh_.point(v).x() == FT(0) || mesh_.point(v).x() == FT(runs_.domain().width);
      const Point image = vertical ? gt_.construct_point_2_object()(q.x(), p.y())
                                   : gt_.construct_point_2_object()(p.x(), q.y());
      const auto there = std::find_if(all.begin(), all.end(), [&](const auto& m) { return m.first == u; });
      if (there == all.end()) {
        all.emplace_back(u, image);
      } else if (std::size_t(there - all.begin()) > k && !(there->second == image)) {
        if (consistent) *consistent = false;
        there->second = image;
      }
    }
    return all;
  }

  /// p with v's fixed coordinates kept (OOF2's moveTo), as a point
  /// without lazy history (phasemesh/internal/exact_number.h).
  Point clamp(Vertex v, const Point& p) const {
    const Mobility m = get(mobility_, v);
    const Point& here = mesh_.point(v);
    return gt_.construct_point_2_object()(can_move_x(m) ? flattened(FT(p.x())) : here.x(),
                                          can_move_y(m) ? flattened(FT(p.y())) : here.y());
  }
  /// Whether moving v to p keeps its fixed coordinates (OOF2's canMoveTo).
  bool can_move_to(Vertex v, const Point& p) const {
    const Mobility m = get(mobility_, v);
    const Point& here = mesh_.point(v);
    return (can_move_x(m) || p.x() == here.x()) && (can_move_y(m) || p.y() == here.y()) &&
           !lands_on_periodic_side(v, p);
  }

  Faces faces_around(Vertex v) const {
    Faces faces;
    for (auto h : CGAL::halfedges_around_target(mesh_.halfedge(v), mesh_))
      if (!mesh_.is_border(h)) faces.push_back(mesh_.face(h));
    return faces;
  }

  /// The average of v's segment neighbours, with v's fixed coordinates kept
  /// (the trial position of Smooth and Fix Illegal Elements).
  Point neighbour_average(Vertex v) const {
    // Summed on the exact values (phasemesh/internal/exact_number.h): with a
    // lazy kernel the average becomes one leaf, not a chain of lazy sums.
    // The coordinates are read from each point's exact value, which a lazy
    // point computes once: x() would make a new lazy number to evaluate at
    // every read.
    using ET = Exact_value_type<FT>;
    ET x(0), y(0);
    const Vertices around = neighbours(v);
    for (Vertex n : around) {
      const auto& e = exact_point(mesh_.point(n));
      x += e.x();
      y += e.y();
    }
    std::size_t count = around.size();
    // A node on a periodic side that moves with its partner has the
    // partner's neighbours too, shifted across the domain (OOF2's
    // PeriodicSkeletonNode.neighborNodes: those along the partner's side
    // count again, as images of its own; only the coordinate along the side
    // matters, the other is kept).
    const Vertex u = move_partners_ && std::size_t(v) < partner_.size() ? partner_[std::size_t(v)] : Vertex();
    if (u != Vertex()) {
      const auto& ev = exact_point(mesh_.point(v));
      const auto& eu = exact_point(mesh_.point(u));
      const bool vertical = ev.x() != eu.x();
      for (Vertex n : neighbours(u)) {
        const auto& e = exact_point(mesh_.point(n));
        x += vertical ? ET(e.x() - eu.x() + ev.x()) : ET(e.x());
        y += vertical ? ET(e.y()) : ET(e.y() - eu.y() + ev.y());
        ++count;
      }
    }
    const ET total = ET(double(count));
    return clamp_exact(v, ET(x / total), ET(y / total));
  }

  /// clamp(v, (x, y)) for the exact values x and y of the coordinates,
  /// without making lazy coordinates to flatten again: a leaf from each.
  template <class ET>
  Point clamp_exact(Vertex v, const ET& x, const ET& y) const {
    const Mobility m = get(mobility_, v);
    const Point& here = mesh_.point(v);
    return gt_.construct_point_2_object()(can_move_x(m) ? FT(x) : here.x(), can_move_y(m) ? FT(y) : here.y());
  }

  Vertices neighbours(Vertex v) const {
    Vertices n;
    for (auto h : CGAL::halfedges_around_target(mesh_.halfedge(v), mesh_)) n.push_back(mesh_.source(h));
    return n;
  }

  const Measure& measure(Face f) {
    if (std::size_t(f) >= cache_.size()) cache_.resize(std::size_t(f) + 1);
    Measure& m = cache_[std::size_t(f)];
    if (!m.valid) m = compute(f);
    return m;
  }

  double energy(const Measure& m) const {
    if (m.illegal) return std::numeric_limits<double>::infinity();
    const double a = criterion_.alpha;
    if (a == 0) return m.shape;
    if (a == 1) return 1 - m.homogeneity;
    return a * (1 - m.homogeneity) + (1 - a) * m.shape;
  }

  double total_energy() {
    double total = 0;
    for (auto f : mesh_.faces()) total += energy(measure(f));
    return total;
  }

  std::size_t illegal_around(Vertex v) {
    std::size_t n = 0;
    for (Face f : faces_around(v)) n += measure(f).illegal ? 1 : 0;
    return n;
  }

  /// Measures `moves` (with the partners', see move_partners) without
  /// keeping them. A move that puts a node on a periodic side it was not on
  /// is illegal.
  Trial_change evaluate(const Moves& requested) {
    bool consistent = true;
    const Moves moves = with_partners(requested, &consistent);
    Faces faces;
    for (const auto& [v, p] : moves)
      for (Face f : faces_around(v))
        if (std::find(faces.begin(), faces.end(), f) == faces.end()) faces.push_back(f);
    double before = 0;
    for (Face f : faces) before += energy(measure(f));
    // A trial that leaves every node where it is (Smooth's average, once a
    // node sits at it) has the elements' own measures, if this mover
    // computed them: the same corners give the same numbers.
    const bool stays = std::all_of(moves.begin(), moves.end(),
                                   [&](const auto& move) { return move.second == mesh_.point(move.first); });
    boost::container::small_vector<Point, 2> old;
    for (const auto& [v, p] : moves) {
      old.push_back(mesh_.point(v));
      mesh_.point(v) = p;
    }
    pending_.clear();
    Trial_change change;
    if (bounded_refusals_ && moves.size() == 1 && !stays) {
      // A lower bound of the energy after the move, from the new shapes and
      // an upper bound of each new homogeneity: if it already exceeds the
      // energy before, the move is refused whatever the areas, and they are
      // not computed.
      const std::optional<double> lower = energy_after_lower_bound(faces, moves[0].first, old[0]);
      if (lower && *lower - before > 1e-9 * (1 + std::abs(before))) {
        mesh_.point(moves[0].first) = old[0];
        pending_moves_.clear();
        change.delta_energy = (*lower - before) / double(faces.size());
        return change;
      }
    }
    double after = 0;
    for (Face f : faces) {
      const Measure& own = cache_[std::size_t(f)]; // measure(f) above made it valid
      const Measure m = stays && !own.adopted ? own : compute(f);
      pending_.push_back({f, m});
      if (m.illegal) change.legal = false;
      after += energy(m);
      if (criterion_.limited() && !m.illegal) {
        const Measure& b = measure(f);
        change.after.push_back({m.homogeneity, m.shape,
                                b.illegal ? std::optional<double>() : std::optional<double>(b.homogeneity),
                                b.illegal ? std::optional<double>() : std::optional<double>(b.shape)});
      }
    }
    for (std::size_t k = 0; k < moves.size(); ++k) mesh_.point(moves[k].first) = old[k];
    change.delta_energy = faces.empty() ? 0.0 : (after - before) / double(faces.size());
    if (periodic_ != Periodicity::none)
      for (const auto& [v, p] : moves)
        if (lands_on_periodic_side(v, p)) change.legal = false;
    if (!consistent) change.legal = false;
    pending_moves_ = moves;
    return change;
  }

  /// Lets evaluate() stop early on a single-node move that the criterion
  /// must refuse (energy_after_lower_bound above the energy before): its
  /// Trial_change then has a delta_energy that is a positive lower bound,
  /// not the value. Only for a caller that compares with 0 and nothing else:
  /// Average Energy at temperature 0 (fiddle_nodes switches it on).
  void bound_refusals(bool on) {
    bounded_refusals_ = on && criterion_.kind == Acceptance_criterion::Kind::average_energy &&
                        needs_homogeneity() && needs_shape();
  }

  /// Applies `moves`; their measurements are reused if `moves` was the last
  /// change evaluated.
  void commit(const Moves& requested) {
    const Moves moves = with_partners(requested);
    const bool measured = moves == pending_moves_;
    for (const auto& [v, p] : moves) mesh_.point(v) = p;
    if (measured) {
      for (const auto& [f, m] : pending_) cache_[std::size_t(f)] = m;
    } else {
      for (const auto& [v, p] : moves)
        for (Face f : faces_around(v)) cache_[std::size_t(f)].valid = false;
    }
  }

  /// The target nodes, in mesh order (never pinned, never corners).
  std::vector<Vertex> targets(const Node_targets& t) {
    std::vector<Vertex> result;
    std::vector<bool> take(mesh_.num_vertices() + mesh_.number_of_removed_vertices(), false);
    using Kind = Node_targets::Kind;
    switch (t.kind) {
    case Kind::all_nodes:
      for (auto v : mesh_.vertices()) take[std::size_t(v)] = true;
      break;
    case Kind::selected_nodes:
      for (std::size_t k : t.selected) {
        if (k >= take.size()) throw Invalid_parameter("selected node " + std::to_string(k) + " does not exist");
        take[k] = true;
      }
      break;
    case Kind::non_boundary_nodes:
      for (auto v : mesh_.vertices()) {
        int category = -2;
        bool same = true;
        for (Face f : faces_around(v)) {
          const int c = measure_category(f);
          if (category == -2) category = c;
          else if (c != category) same = false;
        }
        take[std::size_t(v)] = same;
      }
      break;
    case Kind::selected_elements:
    case Kind::heterogeneous_elements: {
      std::vector<bool> element(mesh_.num_faces() + mesh_.number_of_removed_faces(), t.kind == Kind::selected_elements ? false : true);
      if (t.kind == Kind::selected_elements) {
        for (std::size_t k : t.selected) {
          if (k >= element.size()) throw Invalid_parameter("selected element " + std::to_string(k) + " does not exist");
          element[k] = true;
        }
      } else {
        for (auto f : mesh_.faces()) element[std::size_t(f)] = measure_homogeneity(f) < t.threshold;
      }
      for (auto f : mesh_.faces())
        if (element[std::size_t(f)])
          for (auto v : CGAL::vertices_around_face(mesh_.halfedge(f), mesh_)) take[std::size_t(v)] = true;
      break;
    }
    }
    for (auto v : mesh_.vertices())
      if (take[std::size_t(v)] && movable(v)) result.push_back(v);
    return result;
  }

  /// The measure of a polygon that is not (yet) an element (`corners`: a
  /// contiguous container of its points, counter-clockwise).
  template <class Corners>
  Measure measure_polygon(const Corners& corners) const {
    Measure m = measure_polygon_shape(corners);
    complete_polygon_measure(m, corners);
    return m;
  }
  /// The part of measure_polygon that needs no areas: legality and the shape
  /// energy (complete_polygon_measure adds the homogeneity).
  template <class Corners>
  Measure measure_polygon_shape(const Corners& corners) const {
    Measure m;
    m.valid = true;
    m.illegal = is_illegal_polygon(corners.data(), corners.size(), gt_);
    if (!m.illegal && needs_shape()) m.shape = shape_energy(corners.data(), corners.size(), gt_);
    return m;
  }
  template <class Corners>
  void complete_polygon_measure(Measure& m, const Corners& corners) const {
    if (m.illegal || !needs_homogeneity()) return;
    const auto h = measured_homogeneity(corners.data(), corners.size(), runs_, gt_);
    m.homogeneity = h.homogeneity;
    m.category = h.category;
  }
  /// A lower bound of energy(m) for a measure_polygon_shape measure m of a
  /// legal polygon, whatever its homogeneity: the shape part (the energy's
  /// homogeneity part is >= 0; in floating point too, since rounding is
  /// monotonic).
  double energy_lower_bound(const Measure& m) const {
    const double a = criterion_.alpha;
    if (a == 1) return 0;
    if (a == 0) return m.shape;
    return (1 - a) * m.shape;
  }

  /// The dominant category of f (computed if the energy does not need it).
  int category_of(Face f) { return measure_category(f); }
  /// Takes m (measure_polygon of f's corners, in the order element_points
  /// gives them) as f's measure.
  void remember(Face f, const Measure& m) {
    if (std::size_t(f) >= cache_.size()) cache_.resize(std::size_t(f) + 1);
    cache_[std::size_t(f)] = m;
  }
  /// Forgets f's measure (after a topology change).
  void forget(Face f) {
    if (std::size_t(f) >= cache_.size()) cache_.resize(std::size_t(f) + 1);
    cache_[std::size_t(f)].valid = false;
  }

  /// Fills the cache from f:homogeneity and f:category, which the caller
  /// knows to be true for the current positions (auto_skeleton, after a
  /// Refine or a Rationalize that wrote them); legality and the shape energy
  /// are computed. Without the maps it does nothing.
  void adopt_stored_homogeneity() {
    const auto h = find_property_map<Face, double>(mesh_, "f:homogeneity");
    const auto c = find_property_map<Face, int>(mesh_, "f:category");
    if (!h || !c) return;
    for (auto f : mesh_.faces()) {
      const auto e = element_points(f, mesh_, mesh_.points());
      Measure& m = cache_[std::size_t(f)];
      m = Measure();
      m.valid = true;
      m.adopted = true;
      m.illegal = is_illegal_polygon(e.point.data(), e.size, gt_);
      if (m.illegal) continue;
      m.homogeneity = get(*h, f);
      m.category = get(*c, f);
      m.shape = shape_energy(e.point.data(), e.size, gt_);
    }
  }

  /// Writes every element's homogeneity and category into the face maps.
  void store_measures() {
    auto h = homogeneity_map(mesh_);
    auto c = category_map(mesh_);
    auto s = shape_energy_map(mesh_);
    // The cache holds both parts when the energy needs both; it is true for
    // the current positions (moves commit the measures of their trial).
    const bool cached_full = needs_homogeneity() && needs_shape();
    for (auto f : mesh_.faces()) {
      const std::size_t k = std::size_t(f);
      const Measure m = cached_full && k < cache_.size() && cache_[k].valid ? cache_[k] : compute_full(f);
      put(h, f, m.homogeneity);
      put(c, f, m.category);
      put(s, f, m.illegal ? std::numeric_limits<double>::quiet_NaN() : m.shape);
    }
  }

private:
  bool needs_homogeneity() const { return criterion_.alpha > 0 || criterion_.limited(); }
  bool needs_shape() const { return criterion_.alpha < 1 || criterion_.limited(); }

  Measure compute(Face f) const { return compute_with(f, needs_homogeneity(), needs_shape()); }
  Measure compute_full(Face f) const { return compute_with(f, true, true); }

  Measure compute_with(Face f, bool with_h, bool with_shape) const {
    const auto e = element_points(f, mesh_, mesh_.points());
    Measure m;
    m.valid = true;
    m.illegal = is_illegal_polygon(e.point.data(), e.size, gt_);
    if (m.illegal) return m;
    if (with_h) {
      const auto h = measured_homogeneity(e.point.data(), e.size, runs_, gt_);
      m.homogeneity = h.homogeneity;
      m.category = h.category;
    }
    if (with_shape) m.shape = shape_energy(e.point.data(), e.size, gt_);
    return m;
  }

  // A lower bound of the summed energy of `faces` with node v moved from
  // `from` to its current position, or nothing (an element illegal before or
  // after, or not a triangle or a quad). Moving a corner p of a convex
  // polygon to p' changes every category's area by the signed areas of the
  // triangles (a, p', p) and (p', b, p), a and b its neighbouring corners
  // (the boundary of (a, p', b) less (a, p, b) is theirs); so the dominant
  // category gains at most the positively oriented ones, P, and
  // H' <= (H A + P) / A'. The shape energies are the ones compute() finds.
  std::optional<double> energy_after_lower_bound(const Faces& faces, Vertex v, const Point& from) const {
    const double a = criterion_.alpha;
    const auto [px, py] = corner_coordinates<double>(from, gt_);
    const auto [qx, qy] = corner_coordinates<double>(mesh_.point(v), gt_);
    double lower = 0;
    for (Face f : faces) {
      const Measure& before = cache_[std::size_t(f)];
      if (!before.valid || before.illegal) return std::nullopt;
      // One walk around f: its corners, their doubles, and where v is.
      Point corner[4];
      double x[4], y[4];
      std::size_t n = 0, at = 4;
      for (auto w : CGAL::vertices_around_face(mesh_.halfedge(f), mesh_)) {
        if (n == 4) return std::nullopt;
        corner[n] = mesh_.point(w);
        std::tie(x[n], y[n]) = corner_coordinates<double>(corner[n], gt_);
        if (w == v) at = n;
        ++n;
      }
      if (at == 4 || is_illegal_polygon(corner, n, gt_)) return std::nullopt;
      auto twice_area = [&] {
        double sum = 0;
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t j = i + 1 == n ? 0 : i + 1;
          sum += x[i] * y[j] - x[j] * y[i];
        }
        return sum;
      };
      const double area_after = twice_area() / 2;
      const double qx_here = x[at], qy_here = y[at];
      x[at] = px;
      y[at] = py;
      const double area_before = twice_area() / 2;
      x[at] = qx_here;
      y[at] = qy_here;
      const std::size_t prev = at == 0 ? n - 1 : at - 1, next = at + 1 == n ? 0 : at + 1;
      auto positive = [](double x0, double y0, double x1, double y1, double x2, double y2) {
        return (std::max)(0.0, ((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)) / 2);
      };
      const double gained = positive(x[prev], y[prev], qx, qy, px, py) + positive(qx, qy, x[next], y[next], px, py);
      if (!(area_after > 0) || !(area_before > 0)) return std::nullopt;
      const double h = (std::min)(1.0, (before.homogeneity * area_before + gained) / area_after + 1e-9);
      lower += a * (1 - h) + (1 - a) * shape_energy(corner, n, gt_);
    }
    return lower;
  }

  double measure_homogeneity(Face f) {
    if (needs_homogeneity()) return measure(f).homogeneity;
    return compute_full(f).homogeneity;
  }
  int measure_category(Face f) {
    if (needs_homogeneity()) return measure(f).category;
    return compute_full(f).category;
  }

  Mesh& mesh_;
  const Category_runs& runs_;
  GeomTraits gt_;
  Acceptance_criterion criterion_;
  typename Mesh::template Property_map<Vertex, bool> pinned_;
  typename Mesh::template Property_map<Vertex, Mobility> mobility_;
  Periodicity periodic_ = Periodicity::none;
  bool move_partners_ = false;
  std::vector<Vertex> partner_; // by vertex index; null off the periodic sides (move_partners)
  std::vector<Measure> cache_;
  std::vector<std::pair<Face, Measure>> pending_;
  Moves pending_moves_;
  bool bounded_refusals_ = false;
};

/// The iteration loop of Anneal, Smooth and Snap Anneal: each iteration
/// shuffles the targets and, for each, asks `trials(v)` for candidate move
/// sets, evaluates them and lets the criterion (and, with temperature T > 0,
/// the Metropolis rule exp(-deltaE / T) > r) decide.
///
/// `repeatable_trials` (Smooth passes it): trials(v) depends only on the
/// nodes of the elements at v, as Smooth's neighbour average does. Then, at
/// T = 0, a node whose trials were refused and none of whose elements has
/// changed since would be refused again: it is counted as refused without
/// evaluating its trials again. The result is the same, move for move.
template <class Mesh, class GeomTraits, class Visitor, class Trials>
Node_move_report fiddle_nodes(const char* name, Visitor visitor, Node_mover<Mesh, GeomTraits>& mover,
                              const Node_targets& targets, const Iteration_control& control,
                              double temperature, Random& random, Trials&& trials, bool repeatable_trials = false) {
  control.check();
  if (!(temperature >= 0) || !std::isfinite(temperature))
    throw Invalid_parameter("the temperature must be a finite number >= 0");
  unwrap_visitor(visitor).started(name);
  Node_move_report report;
  report.energy_before = mover.total_energy();
  std::vector<typename Mesh::Vertex_index> nodes;
  std::size_t failures = 0;
  // refused[v]: 0 unknown, 1 refused, 2 refused with every trial illegal; reset
  // when a node of an element at v moves. A side node that moves with its
  // partner also depends on the elements at the partner (its trial and its
  // energy change take them in): it is reset with them.
  const bool skip_refused = repeatable_trials && temperature == 0;
  std::vector<unsigned char> refused_before(skip_refused ? mover.mesh().num_vertices() : 0, 0);
  auto changed_around = [&](typename Mesh::Vertex_index moved) {
    Mesh& mesh = mover.mesh();
    for (auto h : CGAL::halfedges_around_target(mesh.halfedge(moved), mesh))
      if (!mesh.is_border(h))
        for (auto w : CGAL::vertices_around_face(h, mesh)) {
          refused_before[std::size_t(w)] = 0;
          const auto u = mover.partner_of(w);
          if (u != typename Mesh::Vertex_index()) refused_before[std::size_t(u)] = 0;
        }
  };
  // At T = 0 Average Energy only asks whether deltaE < 0: a move proven
  // refused by a bound need not be measured (the same decisions).
  mover.bound_refusals(temperature == 0);
  std::vector<Trial_change> changes; // one node's, kept to reuse its memory
  for (std::size_t iteration = 0; iteration < control.cap(); ++iteration) {
    if (iteration == 0 || targets.kind == Node_targets::Kind::heterogeneous_elements) nodes = mover.targets(targets);
    random.shuffle(nodes);
    const double start = mover.total_energy();
    std::size_t accepted = 0, refused = 0;
    double reduction = 0;
    for (auto v : nodes) {
      if (skip_refused && refused_before[std::size_t(v)]) {
        ++report.moves_tried;
        ++refused;
        ++(refused_before[std::size_t(v)] == 2 ? report.rejected_illegal : report.rejected);
        continue;
      }
      const auto candidates = trials(v);
      if (candidates.empty()) continue;
      changes.clear();
      for (const auto& moves : candidates) changes.push_back(mover.evaluate(moves));
      ++report.moves_tried;
      std::optional<std::size_t> choice = choose_change(mover.criterion(), changes);
      if (!choice && temperature > 0 && changes.size() == 1 && changes[0].legal &&
          (!mover.criterion().limited() || within_limits(mover.criterion(), changes[0])) &&
          std::exp(-changes[0].delta_energy / temperature) > random.uniform())
        choice = 0;
      if (choice) {
        if (*choice + 1 != candidates.size()) mover.evaluate(candidates[*choice]); // keep its measures
        mover.commit(candidates[*choice]);
        ++accepted;
        reduction -= changes[*choice].delta_energy;
        if (skip_refused)
          for (const auto& move : mover.with_partners(candidates[*choice])) changed_around(move.first);
      } else {
        ++refused;
        const bool all_illegal =
            std::all_of(changes.begin(), changes.end(), [](const Trial_change& c) { return !c.legal; });
        ++(all_illegal ? report.rejected_illegal : report.rejected);
        if (skip_refused) refused_before[std::size_t(v)] = all_illegal ? 2 : 1;
      }
    }
    report.accepted += accepted;
    ++report.iterations;
    unwrap_visitor(visitor).progress(name, report.iterations, control.cap());
    if (control.kind == Iteration_control::Kind::conditional) {
      const double rate = accepted + refused ? 100.0 * double(accepted) / double(accepted + refused) : 0.0;
      const double reduction_rate = start > 0 ? 100.0 * reduction / start : 0.0;
      failures = control.succeeds(rate, reduction_rate) ? 0 : failures + 1;
      if (failures > control.extra) break;
    }
  }
  report.energy_after = mover.total_energy();
  mover.store_measures();
  unwrap_visitor(visitor).finished(name);
  return report;
}

/// Keeps removed elements' and nodes' indices from being reused while it
/// lives (Surface_mesh's garbage recycling off), so that sets of indices stay
/// true during a topology pass; restores the mesh's setting at the end.
template <class Mesh>
class No_recycling {
public:
  explicit No_recycling(Mesh& mesh) : mesh_(mesh), recycled_(mesh.does_recycle_garbage()) {
    mesh.set_recycle_garbage(false);
  }
  No_recycling(const No_recycling&) = delete;
  No_recycling& operator=(const No_recycling&) = delete;
  ~No_recycling() { mesh_.set_recycle_garbage(recycled_); }

private:
  Mesh& mesh_;
  bool recycled_;
};

/// The named parameters every node mover reads, resolved.
struct Node_mover_parameters {
  Node_targets targets;
  Acceptance_criterion criterion;
  Iteration_control control;
  double temperature;
  double delta;
  unsigned int seed;
};

/// The acceptance_criterion of `np` (default Average Energy, alpha 0.3), with
/// `alpha`, when given, as its alpha; checked.
template <class NamedParameters>
Acceptance_criterion criterion_parameter(const NamedParameters& np) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  Acceptance_criterion c =
      choose_parameter(get_parameter(np, internal_np::acceptance_criterion), Acceptance_criterion::average_energy());
  c.alpha = choose_parameter(get_parameter(np, internal_np::alpha), c.alpha);
  c.check();
  return c;
}

template <class NamedParameters>
Node_mover_parameters node_mover_parameters(const NamedParameters& np) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  Node_mover_parameters p{
      choose_parameter(get_parameter(np, internal_np::node_targets), Node_targets::all_nodes()),
      criterion_parameter(np),
      choose_parameter(get_parameter(np, internal_np::iteration_control), Iteration_control::fixed(5)),
      choose_parameter(get_parameter(np, internal_np::temperature), 0.0),
      choose_parameter(get_parameter(np, internal_np::delta), 1.0),
      static_cast<unsigned int>(choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u))};
  p.control.check();
  p.targets.check();
  return p;
}

/// The body of Anneal, Smooth and Snap Anneal: resolve the named parameters,
/// make the trial generator with make_trials(mover, random, parameters), and
/// run fiddle_nodes (with the temperature only if `use_temperature`).
template <class Mesh, class NamedParameters, class MakeTrials>
Node_move_report run_node_mover(const char* name, Mesh& mesh, const Category_runs& runs,
                                const NamedParameters& np, bool use_temperature, MakeTrials&& make_trials,
                                bool stored_homogeneity_current = false, bool repeatable_trials = false) {
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  const Kernel gt = parameters::choose_parameter<Kernel>(parameters::get_parameter(np, CGAL::internal_np::geom_traits));
  const Node_mover_parameters p = node_mover_parameters(np);
  Node_mover<Mesh, Kernel> mover(mesh, runs, gt, p.criterion);
  mover.move_partners(true);
  if (stored_homogeneity_current) mover.adopt_stored_homogeneity();
  Random random(p.seed);
  auto trials = make_trials(mover, random, p);
  return fiddle_nodes(name, visitor_of(np), mover, p.targets, p.control, use_temperature ? p.temperature : 0.0,
                      random, trials, repeatable_trials);
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_NODE_MOVER_H
