// phasemesh/internal/node_mover_3.h -- the engine of the 3D node movers
// (anneal_3, smooth_3, surface_smooth_3 and snap_nodes_3; fix_illegal_3
// takes its Node_neighbourhood_3): OOF3D's FiddleNodes, one trial position
// per target node per iteration, kept or refused by the average energy
// criterion (doc/method_3.md sections 8 and 10). Not documented API.
//
// Node_mover_3 keeps every element's homogeneity and shape energy, and the
// elements around every node, so a trial measures only the elements of the
// node it moves. A trial:
// - takes the trial position with the node's fixed coordinates kept
//   (Skeleton_3::move_node); a position outside the box is illegal;
// - is illegal if an element around the node becomes illegal (energy_3.h);
// - has deltaE = the mean effective energy of those elements after, less the
//   mean before (OOF3D's DeputyProvisionalChanges::deltaE: every element
//   weighs one, and in a Snap Nodes move of several nodes an element around
//   two of them counts twice);
// - is kept if it is legal, makes no more suspect elements than there were,
//   and deltaE <= 0; otherwise, if the temperature T > 0 and it is legal,
//   with probability exp(-deltaE / T) > a uniform deviate (OOF3D's order of
//   tests, and of the random numbers drawn).
// With float_positions, every trial position is rounded to the nearest float
// first: OOF3D's node positions are VTK points of type float, so with it
// (and OOF3D's seed) the movers repeat OOF3D's runs node for node.
// The random numbers are OOF3D's: glibc random() on OOF's state (Oof_random),
// rndm() = random() / 2^31, gasdev() Numerical Recipes' polar Box-Muller with
// its second deviate kept for the next call.
#ifndef PHASEMESH_INTERNAL_NODE_MOVER_3_H
#define PHASEMESH_INTERNAL_NODE_MOVER_3_H

#include <phasemesh/category_volumes_3.h>
#include <phasemesh/energy_3.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/oof_random.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/node_targets_3.h>
#include <phasemesh/skeleton_3.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {

/// OOF3D's uniform and Gaussian deviates on its generator.
class Oof_deviates {
public:
  explicit Oof_deviates(unsigned int seed) : random_(seed) {}
  /// rndm(): random() / 2^31, in [0, 1).
  double uniform() { return double(random_.next()) / 2147483648.0; }
  /// gasdev(): a standard normal deviate.
  double normal() {
    if (saved_) {
      saved_ = false;
      return kept_;
    }
    double v1, v2, rsq;
    do {
      v1 = 2.0 * uniform() - 1.0;
      v2 = 2.0 * uniform() - 1.0;
      rsq = v1 * v1 + v2 * v2;
    } while (rsq >= 1.0 || rsq == 0);
    const double fac = std::sqrt(-2.0 * std::log(rsq) / rsq);
    kept_ = v1 * fac;
    saved_ = true;
    return v2 * fac;
  }
  template <class T>
  void shuffle(std::vector<T>& v) {
    random_.shuffle(v);
  }

private:
  Oof_random random_;
  bool saved_ = false;
  double kept_ = 0;
};

/// Whether element e of `skeleton` is illegal (energy_3.h).
template <class K>
bool is_illegal_element_3(const Skeleton_3<K>& skeleton, std::uint32_t e) {
  const auto& t = skeleton.element(e);
  return is_illegal_tetrahedron(skeleton.point(t[0]), skeleton.point(t[1]), skeleton.point(t[2]), skeleton.point(t[3]));
}

/// OOF3D's internal boundary nodes: the nodes whose elements have at least
/// two known dominant categories (category(e) >= 0), in index order.
template <class K, class Category>
std::vector<std::uint32_t> internal_boundary_nodes_3(const Skeleton_3<K>& skeleton, Category category) {
  std::vector<int> first(skeleton.number_of_nodes(), -1);
  std::vector<char> mixed(skeleton.number_of_nodes(), 0);
  for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e) {
    const int c = category(e);
    if (c < 0) continue;
    for (std::uint32_t n : skeleton.element(e)) {
      if (first[n] < 0) first[n] = c;
      else if (first[n] != c) mixed[n] = 1;
    }
  }
  std::vector<std::uint32_t> nodes;
  for (std::uint32_t n = 0; n < skeleton.number_of_nodes(); ++n)
    if (mixed[n]) nodes.push_back(n);
  return nodes;
}

/// The elements around every node of a 3D skeleton, and the neighbour rules
/// the movers and Fix Illegal share.
template <class K>
class Node_neighbourhood_3 {
public:
  using Point = typename K::Point_3;
  using FT = typename K::FT;
  using Node = std::uint32_t;

  explicit Node_neighbourhood_3(const Skeleton_3<K>& skeleton)
      : s_(skeleton), elements_of_(skeleton.number_of_nodes()) {
    for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e)
      for (Node n : skeleton.element(e)) elements_of_[n].push_back(e);
  }

  /// The elements with node n, in index order.
  const std::vector<std::uint32_t>& elements_of(Node n) const { return elements_of_[n]; }

  /// The nodes joined to n by a segment, in index order.
  std::vector<Node> neighbours(Node n) const {
    std::vector<Node> out;
    for (std::uint32_t e : elements_of_[n])
      for (Node m : s_.element(e))
        if (m != n) out.push_back(m);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  /// OOF3D's averageConstrainedNbrPosition: the mean position of the
  /// neighbours that are fixed in every coordinate n is fixed in; n's own
  /// position if there is none.
  Point constrained_average(Node n, const std::vector<Node>& neighbours) const {
    const Mobility_3 fixed = s_.mobility(n);
    FT x(0), y(0), z(0);
    std::size_t count = 0;
    for (Node m : neighbours) {
      if ((s_.mobility(m) & fixed) != fixed) continue;
      const Point& p = s_.point(m);
      x += p.x();
      y += p.y();
      z += p.z();
      ++count;
    }
    if (count == 0) return s_.point(n);
    if constexpr (std::is_floating_point<FT>::value) {
      const FT inverse = 1. / double(count); // OOF3D's sum times 1/n
      return Point(x * inverse, y * inverse, z * inverse);
    } else {
      const FT c = FT(double(count));
      return Point(x / c, y / c, z / c);
    }
  }

private:
  const Skeleton_3<K>& s_;
  std::vector<std::vector<std::uint32_t>> elements_of_;
};

template <class K>
class Node_mover_3 {
public:
  using Point = typename K::Point_3;
  using FT = typename K::FT;
  using Node = std::uint32_t;
  enum class Outcome { accepted, refused, illegal };

  Node_mover_3(Skeleton_3<K>& skeleton, const Voxel_runs_3& runs, double alpha, bool float_positions = false)
      : s_(skeleton), runs_(runs), alpha_(alpha), float_positions_(float_positions), around_(skeleton),
        h_(skeleton.number_of_elements()), shape_(skeleton.number_of_elements()) {
    for (std::uint32_t e = 0; e < skeleton.number_of_elements(); ++e) measure(e, h_[e], shape_[e]);
  }

  double energy(std::uint32_t e) const { return effective_energy_3(alpha_, h_[e].homogeneity, shape_[e]); }
  double total_energy() const {
    double sum = 0;
    for (std::uint32_t e = 0; e < h_.size(); ++e) sum += energy(e);
    return sum;
  }
  bool movable(Node n) const { return !s_.pinned(n) && s_.mobility(n) != 7; }

  /// The target nodes, in index order.
  std::vector<Node> targets(const Node_targets_3& t) const {
    using Kind = Node_targets_3::Kind;
    const Skeleton_3_groups& g = s_.groups();
    std::vector<char> take(s_.number_of_nodes(), 0);
    auto element_nodes = [&](std::uint32_t e) {
      for (Node n : s_.element(e)) take[n] = 1;
    };
    switch (t.kind) {
    case Kind::all_nodes: std::fill(take.begin(), take.end(), 1); break;
    case Kind::selected_nodes:
      for (auto n : g.selected_nodes) take[n] = 1;
      break;
    case Kind::node_group:
      for (auto n : g.node_groups.at(t.group)) take[n] = 1;
      break;
    case Kind::selected_elements:
      for (auto e : g.selected_elements) element_nodes(e);
      break;
    case Kind::element_group:
      for (auto e : g.element_groups.at(t.group)) element_nodes(e);
      break;
    case Kind::heterogeneous_elements:
      for (std::uint32_t e = 0; e < h_.size(); ++e)
        if (h_[e].homogeneity < t.threshold) element_nodes(e);
      break;
    }
    std::vector<Node> nodes;
    for (Node n = 0; n < take.size(); ++n)
      if (take[n] && movable(n)) nodes.push_back(n);
    return nodes;
  }

  /// OOF3D's internal boundary nodes: nodes whose elements have at least
  /// two known dominant categories (movable ones only), in index order.
  std::vector<Node> internal_boundary_nodes() const {
    std::vector<Node> nodes = internal_boundary_nodes_3(s_, [&](std::uint32_t e) { return h_[e].category; });
    nodes.erase(std::remove_if(nodes.begin(), nodes.end(), [&](Node n) { return !movable(n); }), nodes.end());
    return nodes;
  }

  /// The nodes joined to n by a segment, in index order; with
  /// `interface_only`, those whose segment's elements have at least two
  /// known dominant categories (Surface Smooth's neighbours).
  std::vector<Node> neighbours(Node n, bool interface_only = false) const {
    std::vector<Node> out = around_.neighbours(n);
    if (interface_only) {
      std::vector<Node> kept;
      std::vector<std::uint32_t> segment_elements;
      for (Node m : out) {
        segment_elements.clear();
        for (std::uint32_t e : around_.elements_of(n)) {
          const auto& t = s_.element(e);
          if (std::find(t.begin(), t.end(), m) != t.end()) segment_elements.push_back(e);
        }
        if (mixed(segment_elements)) kept.push_back(m);
      }
      out.swap(kept);
    }
    return out;
  }

  Point constrained_average(Node n, const std::vector<Node>& neighbours) const {
    return around_.constrained_average(n, neighbours);
  }

  /// A change moving several nodes at once (one for the movers, up to four
  /// for Snap Nodes).
  using Moves = std::vector<std::pair<Node, Point>>;
  struct Trial {
    bool legal = false;         ///< no element made illegal, no position outside the box
    bool more_suspect = false;  ///< more suspect elements after than before
    double delta = 0;           ///< the change of the mean effective energy of the elements around
  };

  /// Tries moving n to `trial` (its fixed coordinates kept) and keeps the
  /// move or not (see the file comment); `delta` gets deltaE.
  Outcome attempt(Node n, const Point& trial, double temperature, Oof_deviates& random, double& delta) {
    const Moves moves{{n, trial}};
    const Trial t = evaluate(moves);
    delta = t.delta;
    if (!t.legal) return Outcome::illegal;
    bool keep = !t.more_suspect && delta <= 0.0;
    if (!keep && temperature > 0.0) keep = std::exp(-delta / temperature) > random.uniform();
    if (!keep) return Outcome::refused;
    commit(moves);
    return Outcome::accepted;
  }

  /// Measures `moves` (positions rounded to floats with float_positions; the
  /// nodes' fixed coordinates kept) and puts the nodes back. The mean is
  /// OOF3D's: over each moved node's elements in turn, so an element around
  /// two moved nodes counts twice. The measures are kept for commit().
  Trial evaluate(const Moves& moves) {
    Trial trial;
    // OOF3D's list: each moved node's elements in turn, an element around two
    // moved nodes twice (so it weighs twice in deltaE and the suspect counts).
    std::vector<std::uint32_t> around;
    for (const auto& move : moves) {
      const auto& e = around_.elements_of(move.first);
      around.insert(around.end(), e.begin(), e.end());
    }
    std::size_t suspect_before = 0;
    double before = 0;
    for (std::uint32_t e : around) {
      suspect_before += suspect(e);
      before += energy(e);
    }
    std::vector<Point> old;
    for (const auto& [n, p] : moves) {
      old.push_back(s_.point(n));
      place(n, p);
    }
    measured_moves_.clear();
    trial_elements_.clear();
    trial_h_.clear();
    trial_shape_.clear();
    bool illegal = false;
    for (const auto& move : moves) illegal = illegal || outside_box(s_.point(move.first));
    for (std::size_t i = 0; i < around.size() && !illegal; ++i) illegal = is_illegal_element_3(s_, around[i]);
    if (!illegal) {
      trial.legal = true;
      std::size_t suspect_after = 0;
      double after = 0;
      for (std::uint32_t e : around) {
        suspect_after += suspect(e);
        std::size_t i = std::size_t(std::find(trial_elements_.begin(), trial_elements_.end(), e) - trial_elements_.begin());
        if (i == trial_elements_.size()) {
          trial_elements_.push_back(e);
          trial_h_.emplace_back();
          trial_shape_.emplace_back();
          measure(e, trial_h_.back(), trial_shape_.back());
        }
        after += effective_energy_3(alpha_, trial_h_[i].homogeneity, trial_shape_[i]);
      }
      trial.more_suspect = suspect_after > suspect_before;
      const double count = double(around.size());
      trial.delta = after / count - before / count;
      measured_moves_ = moves;
    }
    for (std::size_t i = moves.size(); i-- > 0;) s_.move_node(moves[i].first, old[i]);
    return trial;
  }

  /// Makes `moves` (as evaluate() places them) and takes the measures of the
  /// elements around: evaluate()'s, if it measured these moves last.
  void commit(const Moves& moves) {
    for (const auto& [n, p] : moves) place(n, p);
    if (moves == measured_moves_) {
      for (std::size_t i = 0; i < trial_elements_.size(); ++i) {
        h_[trial_elements_[i]] = trial_h_[i];
        shape_[trial_elements_[i]] = trial_shape_[i];
      }
    } else {
      for (std::uint32_t e : elements_around(moves)) measure(e, h_[e], shape_[e]);
    }
    measured_moves_.clear();
  }

  /// The element's homogeneity (as measured last).
  const Element_homogeneity_3& homogeneity(std::uint32_t e) const { return h_[e]; }

  /// Writes every element's homogeneity, category and shape energy.
  void store() {
    for (std::uint32_t e = 0; e < h_.size(); ++e) {
      s_.set_homogeneity(e, h_[e].homogeneity);
      s_.set_category(e, h_[e].category);
      s_.set_shape_energy(e, shape_[e]);
    }
  }

  /// The voxel's edges, physical units.
  std::array<double, 3> voxel() const {
    const auto& size = runs_.physical_size();
    return {size[0] / double(runs_.width()), size[1] / double(runs_.height()), size[2] / double(runs_.depth())};
  }

  const Skeleton_3<K>& skeleton() const { return s_; }

private:
  void place(Node n, const Point& p) {
    if (float_positions_)
      s_.move_node(n, Point(nearest_float(CGAL::to_double(p.x())), nearest_float(CGAL::to_double(p.y())),
                            nearest_float(CGAL::to_double(p.z()))));
    else
      s_.move_node(n, p);
  }
  bool outside_box(const Point& p) const {
    const auto& size = s_.size();
    return p.x() < 0 || p.y() < 0 || p.z() < 0 || p.x() > size[0] || p.y() > size[1] || p.z() > size[2];
  }
  std::vector<std::uint32_t> elements_around(const Moves& moves) const {
    std::vector<std::uint32_t> out;
    for (const auto& move : moves) {
      const auto& e = around_.elements_of(move.first);
      out.insert(out.end(), e.begin(), e.end());
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  bool mixed(const std::vector<std::uint32_t>& elements) const {
    int first = -1;
    for (std::uint32_t e : elements) {
      const int c = h_[e].category;
      if (c < 0) continue;
      if (first < 0) first = c;
      else if (c != first) return true;
    }
    return false;
  }
  bool suspect(std::uint32_t e) const {
    const auto& t = s_.element(e);
    return is_suspect_tetrahedron(s_.point(t[0]), s_.point(t[1]), s_.point(t[2]), s_.point(t[3]));
  }
  void measure(std::uint32_t e, Element_homogeneity_3& h, double& shape) const {
    const auto& t = s_.element(e);
    const Point &a = s_.point(t[0]), &b = s_.point(t[1]), &c = s_.point(t[2]), &d = s_.point(t[3]);
    h = homogeneity_3(runs_, a, b, c, d);
    shape = Oof3d_shape_energy_3()(a, b, c, d);
  }

  Skeleton_3<K>& s_;
  const Voxel_runs_3& runs_;
  double alpha_;
  bool float_positions_;
  Node_neighbourhood_3<K> around_;
  std::vector<Element_homogeneity_3> h_;
  std::vector<double> shape_;
  // evaluate()'s last legal moves and the measures of the elements around.
  Moves measured_moves_;
  std::vector<std::uint32_t> trial_elements_;
  std::vector<Element_homogeneity_3> trial_h_;
  std::vector<double> trial_shape_;
};

struct Node_mover_3_reads : Reads<internal_np::node_targets_t, internal_np::alpha_t, internal_np::temperature_t,
                                  internal_np::iteration_control_t, internal_np::float_positions_t,
                                  CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};

/// The driver every 3D node mover shares (OOF3D's FiddleNodes::coreProcess
/// once per iteration). `trial(mover, n, random)` gives node n's trial
/// position; `surface` takes the internal boundary nodes as targets, found
/// again every iteration. Works on a copy swapped in at the end (the strong
/// guarantee).
template <class K, class NamedParameters, class Trial>
Node_move_report run_node_mover_3(const char* name, Skeleton_3<K>& skeleton, const Voxel_runs_3& runs,
                                  const NamedParameters& np, bool surface, Trial&& trial) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const Node_targets_3 targets = choose_parameter(get_parameter(np, internal_np::node_targets), Node_targets_3());
  const double alpha = choose_parameter(get_parameter(np, internal_np::alpha), 0.3);
  const double temperature = choose_parameter(get_parameter(np, internal_np::temperature), 0.0);
  const Iteration_control control =
      choose_parameter(get_parameter(np, internal_np::iteration_control), Iteration_control::fixed(5));
  const unsigned int seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 17u);
  const bool float_positions = choose_parameter(get_parameter(np, internal_np::float_positions), false);
  if (!(alpha >= 0 && alpha <= 1)) throw Invalid_parameter("alpha must be in [0, 1]");
  if (!(temperature >= 0) || !std::isfinite(temperature))
    throw Invalid_parameter("the temperature must be a finite number >= 0");
  targets.check();
  control.check();
  const Skeleton_3_groups& g = skeleton.groups();
  using Kind = Node_targets_3::Kind;
  if ((targets.kind == Kind::node_group && !g.node_groups.count(targets.group)) ||
      (targets.kind == Kind::element_group && !g.element_groups.count(targets.group)))
    throw Invalid_parameter("the skeleton has no group named \"" + targets.group + "\" of that kind");
  check_volume_of_skeleton(skeleton, runs, name);

  auto visitor = visitor_of(np);
  unwrap_visitor(visitor).started(name);
  Skeleton_3<K> work(skeleton);
  Node_mover_3<K> mover(work, runs, alpha, float_positions);
  Oof_deviates random(seed);
  Node_move_report report;
  report.energy_before = mover.total_energy();
  std::vector<std::uint32_t> nodes;
  if (!surface) nodes = mover.targets(targets);
  std::size_t failures = 0;
  for (std::size_t iteration = 0; iteration < control.cap(); ++iteration) {
    if (surface) nodes = mover.internal_boundary_nodes();
    // Shuffled in place, as OOF3D does: an iteration shuffles the order the
    // one before left.
    random.shuffle(nodes);
    const std::vector<std::uint32_t>& order = nodes;
    const double start = mover.total_energy();
    std::size_t accepted = 0, refused = 0;
    for (std::uint32_t n : order) {
      const auto position = trial(mover, n, random);
      double delta = 0;
      ++report.moves_tried;
      switch (mover.attempt(n, position, temperature, random, delta)) {
      case Node_mover_3<K>::Outcome::accepted:
        ++accepted;
        break;
      case Node_mover_3<K>::Outcome::refused:
        ++refused;
        ++report.rejected;
        break;
      case Node_mover_3<K>::Outcome::illegal:
        ++refused;
        ++report.rejected_illegal;
        break;
      }
    }
    report.accepted += accepted;
    ++report.iterations;
    unwrap_visitor(visitor).progress(name, report.iterations, control.cap());
    if (control.kind == Iteration_control::Kind::conditional) {
      const double rate = accepted + refused ? 100.0 * double(accepted) / double(accepted + refused) : 0.0;
      const double reduction_rate = start > 0 ? 100.0 * (start - mover.total_energy()) / start : 0.0;
      failures = control.succeeds(rate, reduction_rate) ? 0 : failures + 1;
      if (failures > control.extra) break;
    }
  }
  report.energy_after = mover.total_energy();
  mover.store();
  unwrap_visitor(visitor).finished(name);
  skeleton.swap(work);
  return report;
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_NODE_MOVER_3_H
