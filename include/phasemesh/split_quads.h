// phasemesh/split_quads.h -- Split Quads: cut quadrilaterals into two
// triangles where that follows the phases or lowers the energy (OOF2's
// SplitQuads, doc/method.md section 3.9; the paper's Table I).
//
//   split_quads(mesh, runs, np) -> Topology_report
//
// The target quads are visited in mesh order (no shuffling). Each split
// replaces a quad (n0, n1, n2, n3) by two triangles, along n1-n3 ->
// (n0, n1, n3), (n1, n2, n3), or along n0-n2 -> (n0, n1, n2), (n0, n2, n3);
// the acceptance criterion decides on deltaE = mean E of the two triangles -
// E of the quad.
// - Split_method::geographic (OOF2's default): with c_i the dominant category
//   of the element across edge i (from n_i to n_i+1; none on the domain's
//   side) and s_i = (c_i == c_i+1) -- undefined if neighbour i is missing,
//   false if only neighbour i+1 is -- the signatures (0,1,0,1) and those with
//   one undefined entry propose n1-n3, the mirrored ones (1,0,1,0) propose
//   n0-n2, any other none.
// - Split_method::trial_and_error: both diagonals are candidates.
// Named parameters: element_targets (Element_targets::all_elements()),
// acceptance_criterion (average_energy(0.3)), alpha, split_method,
// visitor, geom_traits (not random_seed: the quads are visited in order).
// Writes f:homogeneity, f:category, f:shape_energy.
#ifndef PHASEMESH_SPLIT_QUADS_H
#define PHASEMESH_SPLIT_QUADS_H

#include <phasemesh/groups.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/rollback.h>
#include <phasemesh/acceptance_criteria.h>
#include <phasemesh/element_targets.h>
#include <phasemesh/internal/node_mover.h>
#include <phasemesh/modifier_visitor.h>

#include <CGAL/boost/graph/Euler_operations.h>

#include <array>
#include <optional>

namespace phasemesh {

/// How split_quads chooses a quad's diagonal.
enum class Split_method { geographic, trial_and_error };

/// What a topology modifier did.
struct Topology_report {
  std::size_t candidates = 0; ///< elements that had a candidate change
  std::size_t accepted = 0;   ///< changes made
  std::size_t elements_before = 0, elements_after = 0;
  double energy_before = 0, energy_after = 0; ///< sums of element energies
};

namespace internal {

template <class Mover>
std::vector<typename Mover::Face> element_target_list(Mover& mover, const Element_targets& t) {
  using Face = typename Mover::Face;
  std::vector<Face> faces;
  auto& mesh = mover.mesh();
  std::vector<Face> all(mesh.faces().begin(), mesh.faces().end());
  if (t.kind == Element_targets::Kind::selected_elements) {
    for (std::size_t k : t.selected) {
      if (k >= all.size()) throw Invalid_parameter("selected element " + std::to_string(k) + " does not exist");
    }
    std::vector<bool> chosen(all.size(), false);
    for (std::size_t k : t.selected) chosen[k] = true;
    for (std::size_t k = 0; k < all.size(); ++k)
      if (chosen[k]) faces.push_back(all[k]);
    return faces;
  }
  for (Face f : all) {
    const auto& m = mover.measure(f);
    if (t.kind == Element_targets::Kind::all_elements ||
        (t.kind == Element_targets::Kind::heterogeneous_elements && !m.illegal && m.homogeneity < t.threshold) ||
        (t.kind == Element_targets::Kind::badly_shaped_elements && !m.illegal && m.shape > t.threshold))
      faces.push_back(f);
  }
  return faces;
}

/// The named parameters every topology modifier reads, resolved.
struct Topology_parameters {
  Element_targets targets;
  Acceptance_criterion criterion;
  unsigned int seed;
};

template <class NamedParameters>
Topology_parameters topology_parameters(const NamedParameters& np) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  Topology_parameters p{
      choose_parameter(get_parameter(np, internal_np::element_targets), Element_targets::all_elements()),
      criterion_parameter(np),
      static_cast<unsigned int>(choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u))};
  p.targets.check();
  return p;
}

} // namespace internal

namespace internal {
/// The named parameters split_quads reads (doc/named_parameters.md).
struct Split_quads_reads : Reads<internal_np::element_targets_t, internal_np::acceptance_criterion_t, internal_np::alpha_t,
            CGAL::internal_np::visitor_t, internal_np::split_method_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Topology_report split_quads(Mesh& mesh, const Category_runs& runs,
                            const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Split_quads_reads>(np);
  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  using Face = typename Mesh::Face_index;
  using Halfedge = typename Mesh::Halfedge_index;
  const Kernel gt = choose_parameter<Kernel>(get_parameter(np, CGAL::internal_np::geom_traits));
  const internal::Topology_parameters p = internal::topology_parameters(np);
  const Element_targets& targets = p.targets;
  const Acceptance_criterion& criterion = p.criterion;
  const Split_method method = choose_parameter(get_parameter(np, internal_np::split_method), Split_method::geographic);
  internal::Node_mover<Mesh, Kernel> mover(mesh, runs, gt, criterion);
  const internal::Group_membership<Mesh> groups(mesh);
  auto visitor = internal::visitor_of(np);
  internal::unwrap_visitor(visitor).started("split_quads");
  Topology_report report;
  report.elements_before = mesh.number_of_faces();
  report.energy_before = mover.total_energy();
  for (Face f : internal::element_target_list(mover, targets)) {
    if (mesh.degree(f) != 4) continue;
    std::array<Halfedge, 4> h; // target(h[k]) = n_k, so edge k (n_k -> n_k+1) is h[k+1]
    std::array<typename Mesh::Point, 4> n;
    {
      std::size_t k = 0;
      for (Halfedge g : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
        h[k] = g; // target(h[k]) = n_k
        n[k] = mesh.point(mesh.target(g));
        ++k;
      }
    }
    // Candidates: diagonal 1-3 (true) or 0-2 (false).
    std::vector<bool> diagonals;
    if (method == Split_method::trial_and_error) {
      diagonals = {true, false};
    } else {
      std::array<std::optional<int>, 4> neighbour; // across edge k, from n_k to n_k+1
      for (std::size_t k = 0; k < 4; ++k) {
        const Halfedge edge = h[(k + 1) % 4]; // from n_k to n_k+1
        const Halfedge across = mesh.opposite(edge);
        if (!mesh.is_border(across)) neighbour[k] = mover.category_of(mesh.face(across));
      }
      std::array<int, 4> s; // 0, 1, or -1 for undefined
      for (std::size_t k = 0; k < 4; ++k) {
        const auto& a = neighbour[k];
        const auto& b = neighbour[(k + 1) % 4];
        s[k] = !a ? -1 : (!b ? 0 : (*a == *b ? 1 : 0));
      }
      auto matches = [&](const std::array<int, 4>& pattern) {
        int undefined = 0;
        for (std::size_t k = 0; k < 4; ++k) {
          if (s[k] == -1) {
            ++undefined;
            continue;
          }
          if (s[k] != pattern[k]) return false;
        }
        return undefined <= 1;
      };
      if (matches({0, 1, 0, 1})) diagonals = {true};
      else if (matches({1, 0, 1, 0})) diagonals = {false};
    }
    if (diagonals.empty()) continue;
    ++report.candidates;
    const double before = mover.energy(mover.measure(f));
    std::vector<Trial_change> changes;
    for (bool one_three : diagonals) {
      const std::vector<typename Mesh::Point> t1 = one_three ? std::vector<typename Mesh::Point>{n[0], n[1], n[3]}
                                                             : std::vector<typename Mesh::Point>{n[0], n[1], n[2]};
      const std::vector<typename Mesh::Point> t2 = one_three ? std::vector<typename Mesh::Point>{n[1], n[2], n[3]}
                                                             : std::vector<typename Mesh::Point>{n[0], n[2], n[3]};
      const auto m1 = mover.measure_polygon(t1), m2 = mover.measure_polygon(t2);
      Trial_change c;
      c.legal = !m1.illegal && !m2.illegal;
      c.delta_energy = (mover.energy(m1) + mover.energy(m2)) / 2 - before;
      if (criterion.limited())
        for (const auto& m : {m1, m2}) c.after.push_back({m.homogeneity, m.shape, std::nullopt, std::nullopt});
      changes.push_back(c);
    }
    const auto choice = choose_change(criterion, changes);
    if (!choice) continue;
    const bool one_three = diagonals[*choice];
    // split_face(a, b) joins target(a) and target(b).
    const Halfedge a = one_three ? h[1] : h[0];
    const Halfedge b = one_three ? h[3] : h[2];
    const auto membership = groups.common(std::vector<Face>{f}); // the halves are in the quad's groups
    const Halfedge diagonal = CGAL::Euler::split_face(a, b, mesh);
    mover.forget(mesh.face(diagonal));
    mover.forget(mesh.face(mesh.opposite(diagonal)));
    groups.give(std::vector<Face>{mesh.face(diagonal), mesh.face(mesh.opposite(diagonal))}, membership);
    ++report.accepted;
  }
  report.elements_after = mesh.number_of_faces();
  report.energy_after = mover.total_energy();
  mover.store_measures();
  internal::unwrap_visitor(visitor).progress("split_quads", 1, 1);
  internal::unwrap_visitor(visitor).finished("split_quads");
  return report;
}

} // namespace phasemesh

#endif // PHASEMESH_SPLIT_QUADS_H
