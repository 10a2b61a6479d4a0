// phasemesh/fix_illegal_elements.h -- Fix Illegal Elements: move nodes of
// illegal elements until none is left (OOF2's FixIllegal in vigilante.py,
// doc/method.md section 3.13).
//
//   fix_illegal_elements(mesh, runs, np) -> Fix_illegal_report
//
// Up to max_fix_illegal_passes = 222 passes (OOF2's). Each pass shuffles the
// illegal elements; for each one still illegal, its nodes in random order are
// moved to the average of their segment neighbours (fixed coordinates kept;
// pinned nodes and corners stay), and a move is kept only if the number of
// illegal elements around the node drops. Elements made illegal join the
// next pass. It stops when nothing is illegal or a pass moves nothing;
// `remaining` says how many illegal elements are left (OOF2 warns "Could not
// remove all illegal elements!"). The only modifier meant for an illegal
// skeleton. Named parameters: random_seed, visitor, geom_traits.
#ifndef PHASEMESH_FIX_ILLEGAL_ELEMENTS_H
#define PHASEMESH_FIX_ILLEGAL_ELEMENTS_H

#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/rollback.h>
#include <phasemesh/internal/node_mover.h>

namespace phasemesh {

/// OOF2's cap on the passes of Fix Illegal Elements.
constexpr std::size_t max_fix_illegal_passes = 222;

/// What fix_illegal_elements did.
struct Fix_illegal_report {
  std::size_t illegal_before = 0;
  std::size_t remaining = 0;
  std::size_t passes = 0;
  std::size_t moves = 0;
};

namespace internal {
/// The named parameters fix_illegal_elements reads (doc/named_parameters.md).
struct Fix_illegal_elements_reads : Reads<CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Fix_illegal_report fix_illegal_elements(Mesh& mesh, const Category_runs& runs,
                                        const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Fix_illegal_elements_reads>(np);
  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  using Face = typename Mesh::Face_index;
  const Kernel gt = parameters::choose_parameter<Kernel>(parameters::get_parameter(np, CGAL::internal_np::geom_traits));
  const auto seed = static_cast<unsigned int>(
      parameters::choose_parameter(parameters::get_parameter(np, CGAL::internal_np::random_seed), 0u));
  internal::Node_mover<Mesh, Kernel> mover(mesh, runs, gt, Acceptance_criterion::unconditional(0.0));
  mover.move_partners(true); // on a periodic skeleton, side nodes move with their partners
  internal::Random random(seed);
  auto illegal = [&] {
    std::vector<Face> faces;
    for (auto f : mesh.faces())
      if (mover.measure(f).illegal) faces.push_back(f);
    return faces;
  };
  auto visitor = internal::visitor_of(np);
  internal::unwrap_visitor(visitor).started("fix_illegal_elements");
  Fix_illegal_report report;
  std::vector<Face> bad = illegal();
  report.illegal_before = bad.size();
  while (!bad.empty() && report.passes < max_fix_illegal_passes) {
    ++report.passes;
    random.shuffle(bad);
    std::size_t moved = 0;
    for (Face f : bad) {
      if (!mover.measure(f).illegal) continue;
      std::vector<typename Mesh::Vertex_index> nodes;
      for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) nodes.push_back(v);
      random.shuffle(nodes);
      for (auto v : nodes) {
        if (!mover.movable(v)) continue;
        const typename decltype(mover)::Moves move{{v, mover.neighbour_average(v)}};
        const std::size_t before = mover.illegal_around(v);
        const auto old = mesh.point(v);
        mover.commit(move);
        if (mover.illegal_around(v) < before) {
          ++moved;
        } else {
          mover.commit({{v, old}});
        }
      }
    }
    report.moves += moved;
    bad = illegal();
    internal::unwrap_visitor(visitor).progress("fix_illegal_elements", report.passes, max_fix_illegal_passes);
    if (moved == 0) break;
  }
  report.remaining = bad.size();
  mover.store_measures();
  internal::unwrap_visitor(visitor).finished("fix_illegal_elements");
  return report;
}

} // namespace phasemesh

#endif // PHASEMESH_FIX_ILLEGAL_ELEMENTS_H
