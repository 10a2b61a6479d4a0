// phasemesh/internal/refine/refine_worker.h -- the worker behind refine()
// (phasemesh/refine.h): marking, signatures, rules. Not documented API.
#ifndef PHASEMESH_INTERNAL_REFINE_REFINE_WORKER_H
#define PHASEMESH_INTERNAL_REFINE_REFINE_WORKER_H

#include <phasemesh/category_runs.h>
#include <phasemesh/energy.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/groups.h>
#include <phasemesh/homogeneity.h>
#include <phasemesh/internal/element_points.h>
#include <phasemesh/internal/exact_number.h>
#include <phasemesh/internal/refine/rules.h>
#include <phasemesh/legality.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton.h>
#include <phasemesh/transition_points.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace phasemesh {

/// How refine() divides a marked segment.
enum class Refinement_divider { bisection, trisection, transition_points };

/// Which rules refine() applies (OOF2's rule sets; Quick is OOF2's default
/// and the one its Auto uses; Large tries more topologies, splits quads
/// into triangles where that lowers the energy, and is slower).
enum class Refinement_rule_set { quick, large };

/// Which elements or segments refine() marks (OOF2's refinement targets).
struct Refinement_targets {
  enum class Kind { heterogeneous_elements, all_elements, selected_elements, badly_shaped_elements,
                    heterogeneous_segments };
  Kind kind = Kind::heterogeneous_elements;
  /// H below which an element (or segment) is a target; for badly shaped
  /// elements, the aspect ratio above which it is one.
  double threshold = 0.9;
  /// Badly shaped elements: consider quads only (OOF2's default).
  bool only_quads = true;
  /// Selected elements: face indices.
  std::vector<std::size_t> selected;

  /// Elements with H < threshold (OOF2's default target, threshold 0.9).
  static Refinement_targets heterogeneous_elements(double threshold = 0.9) {
    Refinement_targets t;
    t.threshold = threshold;
    return t;
  }
  static Refinement_targets all_elements() {
    Refinement_targets t;
    t.kind = Kind::all_elements;
    return t;
  }
  static Refinement_targets selected_elements(std::vector<std::size_t> faces) {
    Refinement_targets t;
    t.kind = Kind::selected_elements;
    t.selected = std::move(faces);
    return t;
  }
  /// The elements of `mesh` for which the face property map `selected`
  /// (value convertible to bool) is true.
  template <class Mesh, class FaceSelectionMap>
  static Refinement_targets selected_elements(const Mesh& mesh, const FaceSelectionMap& selected) {
    std::vector<std::size_t> faces;
    std::size_t k = 0;
    for (auto f : mesh.faces()) {
      if (get(selected, f)) faces.push_back(k);
      ++k;
    }
    return selected_elements(std::move(faces));
  }
  /// Elements whose aspect ratio (from the second moments of their nodes)
  /// exceeds threshold (OOF2: 5.0); their two longest edges are marked
  /// (for quads only if they are opposite).
  static Refinement_targets badly_shaped_elements(double threshold = 5.0, bool only_quads = true) {
    Refinement_targets t;
    t.kind = Kind::badly_shaped_elements;
    t.threshold = threshold;
    t.only_quads = only_quads;
    return t;
  }
  /// Segments whose homogeneity is below threshold (OOF2: 0.9).
  static Refinement_targets heterogeneous_segments(double threshold = 0.9) {
    Refinement_targets t;
    t.kind = Kind::heterogeneous_segments;
    t.threshold = threshold;
    return t;
  }
};

/// What refine() did.
struct Refine_report {
  std::size_t elements_before = 0, elements_after = 0;
  std::size_t nodes_before = 0, nodes_after = 0;
  std::size_t segments_marked = 0;  ///< segments with at least one new node
  std::size_t elements_refined = 0; ///< elements replaced by two or more children
};

namespace internal {

/// What one Refine hands to the next on the same skeleton (auto_skeleton's
/// refinement steps): for each element, in mesh order, the homogeneity that
/// Refine_worker::element_h would measure with `threshold`, where it is
/// known. Only under a floating-point kernel, where that measurement is the
/// one the maps hold; under an exact kernel the measures stay empty.
struct Refine_handover {
  std::vector<std::optional<Measured_homogeneity>> measures;
  double threshold = -1;
};

template <class Mesh, class GeomTraits>
class Refine_worker {
  using FT = typename GeomTraits::FT;
  using Point = typename GeomTraits::Point_2;
  using Key = std::pair<std::size_t, std::size_t>;

  struct Marks {
    std::size_t from, to;
    std::vector<FT> fractions; // measured from `from`
  };

public:
  Refine_worker(Mesh& mesh, const Category_runs& runs, const GeomTraits& gt,
                const Refinement_targets& targets, Refinement_divider divider, double minlength,
                Refinement_rule_set rules, double alpha)
    : mesh_(mesh), runs_(runs), gt_(gt), targets_(targets), divider_(divider),
      minlength_(minlength), rule_set_(rules), alpha_(alpha) {
    if (!(alpha >= 0 && alpha <= 1)) throw Invalid_parameter("alpha must be in [0, 1]");
    check_mesh_fits_domain(mesh, runs.domain());
    if (!(minlength >= 0) || !std::isfinite(minlength))
      throw Invalid_parameter("minlength must be a finite number >= 0 (in pixels)");
    using Kind = Refinement_targets::Kind;
    if ((targets.kind == Kind::heterogeneous_elements || targets.kind == Kind::heterogeneous_segments) &&
        !(targets.threshold > 0 && targets.threshold <= 1))
      throw Invalid_parameter("the homogeneity threshold of the targets must be in (0, 1]");
    if (targets.kind == Kind::badly_shaped_elements && !(targets.threshold >= 1 && std::isfinite(targets.threshold)))
      throw Invalid_parameter("the aspect-ratio threshold of the targets must be a finite number >= 1");
  }

  /// Measures from the Refine before (see Refine_handover), taken where the
  /// threshold is this one's; and where to leave this one's for the next.
  void hand_over(Refine_handover* handover) { handover_ = handover; }

  Refine_report run() {
    load();
    Refine_report report;
    report.elements_before = elements_.size();
    report.nodes_before = points_.size();
    mark();
    if (divider_ == Refinement_divider::transition_points)
      for (auto& [key, m] : marks_) {
        drop_degenerate(m.fractions);
        reduce(m.fractions);
      }
    // An element none of whose candidates is legal (a thin one, with new
    // nodes rounded off its sides) is not refined: its segments lose their
    // marks and the subdivision starts again (rare; at most once per element).
    const std::size_t old_nodes = points_.size();
    for (std::size_t attempt = 0;; ++attempt) {
      try {
        build(report);
        break;
      } catch (const Unrefinable& u) {
        if (attempt > elements_.size()) throw Invalid_skeleton("refinement failed: no legal subdivision");
        const auto& n = elements_[u.element];
        for (std::size_t k = 0; k < n.size(); ++k) {
          const std::size_t a = n[k], b = n[(k + 1) % n.size()];
          const auto found = marks_.find(key_of(a, b));
          if (found != marks_.end()) found->second.fractions.clear();
          if (const auto image = partner_edge(a, b)) {
            const auto other = marks_.find(key_of(image->first, image->second));
            if (other != marks_.end()) other->second.fractions.clear();
          }
        }
        points_.resize(old_nodes);
        edge_nodes_.clear();
        report.elements_refined = 0;
      }
    }
    return report;
  }

private:
  struct Unrefinable {
    std::size_t element;
  };

  // ---- the old skeleton, as node positions and element node lists --------
  void load() {
    std::vector<std::size_t> index(mesh_.num_vertices() + mesh_.number_of_removed_vertices());
    for (auto v : mesh_.vertices()) {
      index[std::size_t(v)] = points_.size();
      points_.push_back(mesh_.point(v));
      old_vertices_.push_back(v);
    }
    for (auto f : mesh_.faces()) {
      std::vector<std::size_t> nodes;
      for (auto v : CGAL::vertices_around_face(mesh_.halfedge(f), mesh_)) nodes.push_back(index[std::size_t(v)]);
      if (nodes.size() != 3 && nodes.size() != 4)
        throw Invalid_skeleton("refine needs triangles and quadrilaterals; element " +
                               std::to_string(elements_.size()) + " has " +
                               std::to_string(nodes.size()) + " sides");
      elements_.push_back(nodes);
      old_faces_.push_back(f);
    }
    load_partners();
    homogeneity_.assign(elements_.size(), std::nullopt);
    if (handover_ && handover_->threshold == targets_.threshold && handover_->measures.size() == elements_.size())
      homogeneity_ = handover_->measures;
    for (std::size_t e : targets_.selected)
      if (e >= elements_.size())
        throw Invalid_parameter("selected element " + std::to_string(e) + " does not exist (the skeleton has " +
                                std::to_string(elements_.size()) + ")");
  }

  // ---- periodicity: each node on a periodic side and its image ----------
  static constexpr std::size_t none = std::size_t(-1);
  void load_partners() {
    periodic_ = periodicity(mesh_);
    const Domain& d = runs_.domain();
    auto match = [&](bool vertical, std::vector<std::size_t>& partner) {
      partner.assign(points_.size(), none);
      std::vector<std::pair<FT, std::size_t>> low, high;
      const FT top = vertical ? FT(d.width) : FT(d.height);
      for (std::size_t k = 0; k < points_.size(); ++k) {
        const FT across = vertical ? points_[k].x() : points_[k].y(), along = vertical ? points_[k].y() : points_[k].x();
        if (across == FT(0)) low.emplace_back(along, k);
        if (across == top) high.emplace_back(along, k);
      }
      auto by_position = [](const auto& a, const auto& b) { return a.first < b.first; };
      std::sort(low.begin(), low.end(), by_position);
      std::sort(high.begin(), high.end(), by_position);
      if (low.size() != high.size())
        throw Invalid_skeleton("the periodic sides of the skeleton do not match (check_skeleton)");
      for (std::size_t k = 0; k < low.size(); ++k) {
        if (low[k].first != high[k].first)
          throw Invalid_skeleton("the periodic sides of the skeleton do not match (check_skeleton)");
        partner[low[k].second] = high[k].second;
        partner[high[k].second] = low[k].second;
      }
    };
    if (periodic_in_x(periodic_)) match(true, partner_x_);
    if (periodic_in_y(periodic_)) match(false, partner_y_);
  }

  /// The image (partner a, partner b) of a segment on a periodic side, if it
  /// is one.
  std::optional<std::pair<std::size_t, std::size_t>> partner_edge(std::size_t a, std::size_t b) const {
    if (periodic_ == Periodicity::none || a >= old_vertices_.size() || b >= old_vertices_.size())
      return std::nullopt; // (new nodes are never the ends of a marked segment)
    const Domain& d = runs_.domain();
    if (periodic_in_x(periodic_) && points_[a].x() == points_[b].x() &&
        (points_[a].x() == FT(0) || points_[a].x() == FT(d.width)) && partner_x_[a] != none && partner_x_[b] != none)
      return std::make_pair(partner_x_[a], partner_x_[b]);
    if (periodic_in_y(periodic_) && points_[a].y() == points_[b].y() &&
        (points_[a].y() == FT(0) || points_[a].y() == FT(d.height)) && partner_y_[a] != none && partner_y_[b] != none)
      return std::make_pair(partner_y_[a], partner_y_[b]);
    return std::nullopt;
  }

  /// OOF2's periodic marking: the image of a marked side segment gets the
  /// same fractions, in its own orientation (from the image of a).
  void mark_partner(std::size_t a, std::size_t b) {
    const auto image = partner_edge(a, b);
    if (!image) return;
    const Marks& m = marks_.at(key_of(a, b));
    const std::vector<FT> from_a = m.from == a ? m.fractions : reversed(m.fractions);
    const auto [pa, pb] = *image;
    marks_[key_of(pa, pb)] = pa < pb ? Marks{pa, pb, from_a} : Marks{pb, pa, reversed(from_a)};
  }

  // An element's homogeneity, and whether it is below the targets' threshold
  // and exactly 1 (an illegal element: H = 0, category -1).
  const Measured_homogeneity& element_h(std::size_t e) {
    if (!homogeneity_[e]) {
      std::vector<Point> p;
      for (std::size_t n : elements_[e]) p.push_back(points_[n]);
      Measured_homogeneity h;
      h.below = true;
      if (!is_illegal_polygon(p.data(), p.size(), gt_))
        h = measured_homogeneity(p.data(), p.size(), runs_, gt_, targets_.threshold, true);
      homogeneity_[e] = h;
    }
    return *homogeneity_[e];
  }

  // The homogeneity and category stored for a new element.
  Measured_homogeneity stored_h(const Element_points<Point>& e) const {
    if (is_illegal_polygon(e.point.data(), e.size, gt_)) return {};
    return measured_homogeneity(e.point.data(), e.size, runs_, gt_);
  }

  // ---- marking ------------------------------------------------------------
  static Key key_of(std::size_t a, std::size_t b) { return {(std::min)(a, b), (std::max)(a, b)}; }

  FT pixel_length2(std::size_t a, std::size_t b) const {
    const Domain& d = runs_.domain();
    const FT dx = FT(d.width) / FT(double(d.pixels_x)), dy = FT(d.height) / FT(double(d.pixels_y));
    const FT u = (points_[b].x() - points_[a].x()) / dx, v = (points_[b].y() - points_[a].y()) / dy;
    return u * u + v * v;
  }

  static std::vector<FT> reversed(const std::vector<FT>& f) {
    std::vector<FT> r;
    for (auto it = f.rbegin(); it != f.rend(); ++it) r.push_back(FT(1) - *it);
    return r;
  }

  void mark_edge(std::size_t a, std::size_t b) {
    const Key key = key_of(a, b);
    if (divider_ != Refinement_divider::transition_points) {
      if (marks_.count(key)) return; // a segment is marked once
      const FT m2 = FT(minlength_) * FT(minlength_);
      std::vector<FT> f;
      if (divider_ == Refinement_divider::bisection) {
        if (pixel_length2(a, b) >= FT(4) * m2) f = {FT(1) / FT(2)};
      } else if (pixel_length2(a, b) >= FT(9) * m2) {
        f = {FT(1) / FT(3), FT(2) / FT(3)};
      }
      marks_[key] = a < b ? Marks{a, b, f} : Marks{b, a, reversed(f)};
      mark_partner(a, b);
      return;
    }
    // Transition points: fractions of the section ends along a -> b.
    std::vector<FT> F;
    const auto sections = segment_sections(points_[a], points_[b], runs_, minlength_, gt_);
    const auto ab = gt_.construct_vector_2_object()(points_[a], points_[b]);
    const FT length2 = gt_.compute_squared_length_2_object()(ab);
    for (std::size_t k = 0; k + 1 < sections.size(); ++k)
      F.push_back(gt_.compute_scalar_product_2_object()(
                      gt_.construct_vector_2_object()(points_[a], sections[k].end), ab) /
                  length2);
    auto found = marks_.find(key);
    if (found == marks_.end()) {
      marks_[key] = a < b ? Marks{a, b, F} : Marks{b, a, reversed(F)};
      mark_partner(a, b);
      return;
    }
    const std::vector<FT> G = found->second.from == a ? found->second.fractions : reversed(found->second.fractions);
    if (F.empty() && G.empty()) return;
    const double tolerance = minlength_ / std::sqrt(CGAL::to_double(pixel_length2(a, b)));
    std::vector<FT> merged;
    std::size_t i = 0, j = 0;
    while (i < F.size() && j < G.size()) {
      if (std::abs(CGAL::to_double(G[j]) - CGAL::to_double(F[i])) <= tolerance) {
        merged.push_back((F[i] + G[j]) / FT(2));
        ++i;
        ++j;
      } else if (F[i] < G[j]) {
        merged.push_back(F[i++]);
      } else {
        merged.push_back(G[j++]);
      }
    }
    merged.insert(merged.end(), F.begin() + long(i), F.end());
    merged.insert(merged.end(), G.begin() + long(j), G.end());
    found->second = Marks{a, b, merged}; // in the second element's direction
    mark_partner(a, b);
  }

  // A transition point at an end of its segment, or at another one, would
  // make a child of zero area (possible with minlength 0 only): dropped.
  static void drop_degenerate(std::vector<FT>& f) {
    constexpr double eps = 1e-9;
    std::vector<FT> kept;
    for (const FT& x : f) {
      const double d = CGAL::to_double(x);
      if (d <= eps || d >= 1 - eps) continue;
      if (!kept.empty() && d - CGAL::to_double(kept.back()) <= eps) continue;
      kept.push_back(x);
    }
    f = std::move(kept);
  }

  // The most even pair of marks (rules 10.9).
  static void reduce(std::vector<FT>& f) {
    if (f.size() <= 2) return;
    double best = 10;
    std::size_t pi = 0, pj = 1;
    for (std::size_t i = 0; i + 1 < f.size(); ++i)
      for (std::size_t j = i + 1; j < f.size(); ++j) {
        const double a = CGAL::to_double(f[i]), b = CGAL::to_double(f[j]);
        const double d = a * a + (b - a) * (b - a) + (1 - b) * (1 - b);
        if (d < best) {
          best = d;
          pi = i;
          pj = j;
        }
      }
    f = {f[pi], f[pj]};
  }

  void mark_element(std::size_t e) {
    const auto& n = elements_[e];
    for (std::size_t k = 0; k < n.size(); ++k) mark_edge(n[k], n[(k + 1) % n.size()]);
  }

  void mark() {
    using Kind = Refinement_targets::Kind;
    switch (targets_.kind) {
    case Kind::heterogeneous_elements:
      for (std::size_t e = 0; e < elements_.size(); ++e)
        if (element_h(e).below) mark_element(e);
      break;
    case Kind::all_elements:
      for (std::size_t e = 0; e < elements_.size(); ++e) mark_element(e);
      break;
    case Kind::selected_elements: {
      std::vector<bool> chosen(elements_.size(), false);
      for (std::size_t e : targets_.selected) chosen[e] = true;
      for (std::size_t e = 0; e < elements_.size(); ++e)
        if (chosen[e]) mark_element(e);
      break;
    }
    case Kind::badly_shaped_elements:
      for (std::size_t e = 0; e < elements_.size(); ++e) mark_badly_shaped(e);
      break;
    case Kind::heterogeneous_segments:
      for (std::size_t e = 0; e < elements_.size(); ++e) {
        const auto& n = elements_[e];
        for (std::size_t k = 0; k < n.size(); ++k) {
          const std::size_t a = n[k], b = n[(k + 1) % n.size()];
          if (marks_.count(key_of(a, b)) || !examined_.insert(key_of(a, b)).second) continue;
          if (segment_homogeneity(points_[a], points_[b], runs_, gt_).homogeneity < targets_.threshold)
            mark_edge(a, b);
        }
      }
      break;
    }
  }

  // OOF2's aspect-ratio target: the eigenvalues of the nodes' second moments.
  void mark_badly_shaped(std::size_t e) {
    const auto& n = elements_[e];
    if (targets_.only_quads && n.size() != 4) return;
    double cx = 0, cy = 0;
    for (std::size_t k : n) {
      cx += CGAL::to_double(points_[k].x());
      cy += CGAL::to_double(points_[k].y());
    }
    cx /= double(n.size());
    cy /= double(n.size());
    double xx = 0, xy = 0, yy = 0;
    for (std::size_t k : n) {
      const double x = CGAL::to_double(points_[k].x()) - cx, y = CGAL::to_double(points_[k].y()) - cy;
      xx += x * x;
      xy += x * y;
      yy += y * y;
    }
    const double mean = (xx + yy) / 2, root = std::sqrt((xx - yy) * (xx - yy) / 4 + xy * xy);
    const double lmax = mean + root, lmin = mean - root;
    if (!(lmax > 0) || !(lmin / lmax < 1 / (targets_.threshold * targets_.threshold))) return;
    // the two longest edges
    std::vector<std::pair<FT, std::size_t>> lengths;
    for (std::size_t k = 0; k < n.size(); ++k)
      lengths.push_back({gt_.compute_squared_distance_2_object()(points_[n[k]], points_[n[(k + 1) % n.size()]]), k});
    std::stable_sort(lengths.begin(), lengths.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    const std::size_t k0 = lengths[0].second, k1 = lengths[1].second;
    if (n.size() == 4 && (k0 + 2) % 4 != k1) return;
    for (std::size_t k : {(std::min)(k0, k1), (std::max)(k0, k1)}) mark_edge(n[k], n[(k + 1) % n.size()]);
  }

  // ---- building the refined skeleton -------------------------------------
  /// The marks of the directed edge a -> b as OOF2's fetch gives them.
  std::size_t mark_count(std::size_t a, std::size_t b) const {
    const auto found = marks_.find(key_of(a, b));
    return found == marks_.end() ? 0 : found->second.fractions.size();
  }

  /// The new nodes on segment a -> b, ordered from a (made on first use).
  std::vector<std::size_t> edge_nodes(std::size_t a, std::size_t b) {
    const Key key = key_of(a, b);
    auto made = edge_nodes_.find(key);
    const auto found = marks_.find(key);
    const auto image = partner_edge(a, b);
    if (made == edge_nodes_.end() && image && edge_nodes_.count(key_of(image->first, image->second))) {
      // The image of a side segment whose nodes exist: the same positions
      // along the side, exactly, on this side (OOF2's getNewEdgeNodes).
      const std::vector<std::size_t> theirs = edge_nodes(image->first, image->second); // from a's image
      const bool vertical = points_[a].x() == points_[b].x();
      std::vector<std::size_t> nodes;
      for (const std::size_t q : theirs) {
        const Point pq = points_[q];
        points_.push_back(vertical ? gt_.construct_point_2_object()(points_[a].x(), pq.y())
                                   : gt_.construct_point_2_object()(pq.x(), points_[a].y()));
        nodes.push_back(points_.size() - 1);
      }
      made = edge_nodes_.emplace(key, std::make_pair(a, nodes)).first;
    }
    if (made == edge_nodes_.end()) {
      std::vector<std::size_t> nodes;
      if (found != marks_.end()) {
        const Point pu = points_[found->second.from]; // copies: points_ grows below
        const Point pv = points_[found->second.to];
        for (const FT& f : found->second.fractions) {
          // A coordinate the two ends share (a side of the domain) is copied.
          // Computed on the exact values (the ones new_node() would flatten
          // lazy coordinates to; the coordinates themselves otherwise).
          const auto &eu = exact_point(pu), &ev = exact_point(pv);
          const auto& ef = exact_value(f);
          using ET = Exact_value_type<FT>;
          const ET x = eu.x() == ev.x() ? ET(eu.x()) : ET((ET(1) - ef) * eu.x() + ef * ev.x());
          const ET y = eu.y() == ev.y() ? ET(eu.y()) : ET((ET(1) - ef) * eu.y() + ef * ev.y());
          points_.push_back(gt_.construct_point_2_object()(FT(x), FT(y)));
          nodes.push_back(points_.size() - 1);
        }
      }
      made = edge_nodes_.emplace(key, std::make_pair(found == marks_.end() ? a : found->second.from, nodes)).first;
    }
    std::vector<std::size_t> nodes = made->second.second;
    if (made->second.first != a) std::reverse(nodes.begin(), nodes.end());
    return nodes;
  }

  std::size_t new_node(const Point& p) {
    points_.push_back(gt_.construct_point_2_object()(flattened(FT(p.x())), flattened(FT(p.y()))));
    return points_.size() - 1;
  }

  Point label_point(const Rule_label& l, const std::vector<std::size_t>& corner,
                    const std::vector<std::vector<std::size_t>>& edge, const Point& centre,
                    const std::vector<Point>& interior) const {
    switch (l.kind) {
    case Rule_label::corner: return points_[corner[std::size_t(l.index)]];
    case Rule_label::edge: return points_[edge[std::size_t(l.index)][std::size_t(l.which)]];
    case Rule_label::centre: return centre;
    case Rule_label::point: return interior[std::size_t(l.index)];
    }
    return centre;
  }

  std::vector<Point> interior_points(const Rule_candidate& c, const std::vector<std::size_t>& corner,
                                     const std::vector<std::vector<std::size_t>>& edge,
                                     const Point& centre) const {
    std::vector<Point> interior;
    for (const auto& terms : c.points) {
      FT x(0), y(0);
      for (const Rule_term& t : terms) {
        const Point p = label_point(t.label, corner, edge, centre, interior);
        const FT w = FT(double(t.numerator)) / FT(double(t.denominator));
        x += w * p.x();
        y += w * p.y();
      }
      interior.push_back(gt_.construct_point_2_object()(x, y));
    }
    return interior;
  }

  // The candidate energy of rules 5.
  bool candidate_legal(const Rule_candidate& c, const std::vector<std::size_t>& corner,
                       const std::vector<std::vector<std::size_t>>& edge, const Point& centre) const {
    const std::vector<Point> interior = interior_points(c, corner, edge, centre);
    std::vector<Point> p;
    for (const auto& child : c.children) {
      p.clear();
      for (const Rule_label& l : child) p.push_back(label_point(l, corner, edge, centre, interior));
      if (is_illegal_polygon(p.data(), p.size(), gt_)) return false;
    }
    return true;
  }

  // The candidate's energy (nothing if a child is illegal); `measures`, if
  // given, receives each child's measure (none for a homogeneous parent's).
  std::optional<double> candidate_energy(const Rule_candidate& c, const std::vector<std::size_t>& corner,
                                         const std::vector<std::vector<std::size_t>>& edge,
                                         const Point& centre, bool homogeneous_parent,
                                         std::vector<Measured_homogeneity>* measures = nullptr) const {
    const std::vector<Point> interior = interior_points(c, corner, edge, centre);
    double area_sum = 0, weighted = 0, shape_sum = 0;
    if (measures) measures->clear();
    for (const auto& child : c.children) {
      std::vector<Point> p;
      for (const Rule_label& l : child) p.push_back(label_point(l, corner, edge, centre, interior));
      if (is_illegal_polygon(p.data(), p.size(), gt_)) return std::nullopt;
      Element_points<Point> e;
      for (std::size_t k = 0; k < p.size(); ++k) e.point[k] = p[k];
      e.size = p.size();
      const double a = CGAL::to_double(element_area(e, gt_));
      double h = 1.0;
      if (!homogeneous_parent) {
        const Measured_homogeneity m = measured_homogeneity(p.data(), p.size(), runs_, gt_);
        h = m.homogeneity;
        if (measures) measures->push_back(m);
      }
      area_sum += a;
      weighted += a * h;
      shape_sum += shape_energy(p.data(), p.size(), gt_);
    }
    return alpha_ * (1 - weighted / area_sum) + (1 - alpha_) * shape_sum / double(c.children.size());
  }

  void build(Refine_report& report) {
    constexpr bool floating = std::is_floating_point<Exact_value_type<FT>>::value;
    const auto& rules = rule_set_ == Refinement_rule_set::large ? large_rule_set() : quick_rule_set();
    std::vector<std::vector<std::size_t>> children;
    std::vector<std::size_t> parent; // the old element of each child
    std::vector<std::optional<Measured_homogeneity>> child_h;
    // measured[k]: child k's measure where it was taken (the chosen
    // candidate's trial, or marking for an element left as it was), for
    // corners in the order of children[k].
    std::vector<std::optional<Measured_homogeneity>> measured;
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const auto& n = elements_[e];
      const std::size_t N = n.size();
      std::vector<std::size_t> m(N);
      for (std::size_t k = 0; k < N; ++k) m[k] = mark_count(n[k], n[(k + 1) % N]);
      std::size_t rotation = 0, best = 0;
      for (std::size_t i = 0; i < N; ++i) {
        std::size_t value = 0;
        for (std::size_t k = 0; k < N; ++k) value = value * 32 + m[(i + k) % N];
        if (i == 0 || value > best) {
          best = value;
          rotation = i;
        }
      }
      std::string signature;
      for (std::size_t k = 0; k < N; ++k) signature += char('0' + m[(rotation + k) % N]);
      const auto rule = rules.find(signature);
      if (rule == rules.end())
        throw Invalid_skeleton("no refinement rule for signature " + signature);
      std::vector<std::size_t> corner(N);
      for (std::size_t k = 0; k < N; ++k) corner[k] = n[(rotation + k) % N];
      std::vector<std::vector<std::size_t>> edge(N);
      for (std::size_t k = 0; k < N; ++k) edge[k] = edge_nodes(corner[k], corner[(k + 1) % N]);
      FT cx(0), cy(0);
      for (std::size_t k : corner) {
        cx += points_[k].x();
        cy += points_[k].y();
      }
      const Point centre = gt_.construct_point_2_object()(cx / FT(double(N)), cy / FT(double(N)));
      const bool homogeneous_parent = homogeneity_[e] && homogeneity_[e]->homogeneous;
      const std::vector<Rule_candidate> split = rule->second.selection == Rule_selection::best_split
                                                    ? split_variants(rule->second.candidates)
                                                    : std::vector<Rule_candidate>();
      const std::vector<Rule_candidate>& candidates =
          rule->second.selection == Rule_selection::best_split ? split : rule->second.candidates;
      std::size_t chosen = 0;
      std::vector<Measured_homogeneity> chosen_measures; // of its children, if it was measured
      if (rule->second.selection != Rule_selection::fixed) {
        // OOF2's theBetter: the first candidate lower by more than 1e-10 than
        // every legal one before it.
        double best_energy = 100000;
        std::optional<std::size_t> choice;
        std::vector<Measured_homogeneity> trial;
        for (std::size_t c = 0; c < candidates.size(); ++c) {
          const auto energy = candidate_energy(candidates[c], corner, edge, centre, homogeneous_parent, &trial);
          if (energy && *energy < best_energy - 1e-10) {
            best_energy = *energy;
            choice = c;
            chosen_measures.swap(trial);
          }
        }
        if (!choice) throw Unrefinable{e};
        chosen = *choice;
      } else if (N == 3 ? m[0] + m[1] + m[2] > 0 : m[0] + m[1] + m[2] + m[3] > 0) {
        if (!candidate_legal(candidates[0], corner, edge, centre)) throw Unrefinable{e};
      }
      const Rule_candidate& candidate = candidates[chosen];
      // Interior nodes of the chosen candidate only, and only those its
      // children use (a signature's rows share one list of points, and not
      // every row uses them all: Large 2222, 2221).
      std::vector<Point> interior = interior_points(candidate, corner, edge, centre);
      std::vector<std::optional<std::size_t>> interior_ids(interior.size());
      std::optional<std::size_t> centre_id;
      const std::size_t first_child = children.size();
      for (const auto& child : candidate.children) {
        std::vector<std::size_t> ids;
        for (const Rule_label& l : child) {
          switch (l.kind) {
          case Rule_label::corner: ids.push_back(corner[std::size_t(l.index)]); break;
          case Rule_label::edge: ids.push_back(edge[std::size_t(l.index)][std::size_t(l.which)]); break;
          case Rule_label::point: {
            auto& id = interior_ids[std::size_t(l.index)];
            if (!id) id = new_node(interior[std::size_t(l.index)]);
            ids.push_back(*id);
            break;
          }
          case Rule_label::centre:
            if (!centre_id) centre_id = new_node(centre);
            ids.push_back(*centre_id);
            break;
          }
        }
        if (chosen_measures.size() == candidate.children.size())
          measured.push_back(chosen_measures[children.size() - first_child]);
        else if (floating && ids == n && homogeneity_[e] && homogeneity_[e]->category >= 0)
          measured.push_back(homogeneity_[e]); // the same function as stored_h under doubles
        else
          measured.push_back(std::nullopt);
        children.push_back(ids);
        parent.push_back(e);
        child_h.push_back(homogeneous_parent ? homogeneity_[e] : std::nullopt);
      }
      if (candidate.children.size() > 1) ++report.elements_refined;
    }
    // The new skeleton, with the old nodes first, in order.
    Mesh result;
    std::vector<typename Mesh::Vertex_index> vertex;
    for (const Point& p : points_) vertex.push_back(result.add_vertex(p));
    for (const auto& c : children) {
      std::vector<typename Mesh::Vertex_index> face;
      for (std::size_t id : c) face.push_back(vertex[id]);
      if (result.add_face(face) == Mesh::null_face())
        throw Invalid_skeleton("refinement produced a non-manifold skeleton");
    }
    auto pinned = pinned_map(result);
    if (const auto old_pinned = find_property_map<typename Mesh::Vertex_index, bool>(mesh_, "v:pinned"))
      for (std::size_t k = 0; k < old_vertices_.size(); ++k) put(pinned, vertex[k], get(*old_pinned, old_vertices_[k]));
    // The groups (phasemesh/groups.h): an old node keeps its own, a child
    // element has its parent's, a new node has none.
    for (const std::string& name : node_group_names(mesh_)) {
      const auto from = node_group_map(mesh_, name);
      const auto to = node_group_map(result, name);
      for (std::size_t k = 0; k < old_vertices_.size(); ++k) put(to, vertex[k], get(from, old_vertices_[k]));
    }
    for (const std::string& name : element_group_names(mesh_)) {
      const auto from = element_group_map(mesh_, name);
      const auto to = element_group_map(result, name);
      std::size_t k = 0;
      for (auto f : result.faces()) put(to, f, get(from, old_faces_[parent[k++]]));
    }
    assign_boundary_mobility(result, runs_.domain());
    // A homogeneous parent passes H = 1 and its category to its children.
    auto h_map = homogeneity_map(result);
    auto c_map = category_map(result);
    // An element keeps the measure taken of it above if its corners start
    // where children[k] does (the same corners in the same order give the
    // same numbers); under a floating-point kernel every measure goes to the
    // next Refine.
    if (handover_) {
      handover_->measures.assign(floating ? result.number_of_faces() : 0, std::nullopt);
      handover_->threshold = targets_.threshold;
    }
    std::size_t k = 0;
    for (auto f : result.faces()) {
      Measured_homogeneity h;
      if (child_h[k])
        h = *child_h[k];
      else if (measured[k] && result.target(result.halfedge(f)) == vertex[children[k].front()])
        h = *measured[k];
      else
        h = stored_h(element_points(f, result, result.points()));
      put(h_map, f, h.homogeneity);
      put(c_map, f, h.category);
      if (floating && handover_ && !child_h[k] && h.category >= 0) {
        h.homogeneous = h.homogeneity == 1.0;
        h.below = h.homogeneity < targets_.threshold;
        handover_->measures[k] = h;
      }
      ++k;
    }
    for (const auto& [key, m] : marks_) report.segments_marked += m.fractions.empty() ? 0 : 1;
    report.elements_after = result.number_of_faces();
    report.nodes_after = result.number_of_vertices();
    set_periodicity(result, periodic_);
    mesh_ = std::move(result);
  }

  Mesh& mesh_;
  const Category_runs& runs_;
  GeomTraits gt_;
  Refinement_targets targets_;
  Refinement_divider divider_;
  double minlength_;
  Refinement_rule_set rule_set_;
  double alpha_;
  std::vector<Point> points_;
  std::vector<typename Mesh::Vertex_index> old_vertices_;
  std::vector<typename Mesh::Face_index> old_faces_; ///< by element index
  std::vector<std::vector<std::size_t>> elements_;
  std::vector<std::optional<Measured_homogeneity>> homogeneity_;
  Refine_handover* handover_ = nullptr;
  std::map<Key, Marks> marks_;
  std::set<Key> examined_; // heterogeneous segments already measured
  std::map<Key, std::pair<std::size_t, std::vector<std::size_t>>> edge_nodes_;
  Periodicity periodic_ = Periodicity::none;
  std::vector<std::size_t> partner_x_, partner_y_; // by index in points_; `none` off the periodic sides
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_REFINE_REFINE_WORKER_H
