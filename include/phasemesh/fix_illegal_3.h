// phasemesh/fix_illegal_3.h -- Fix Illegal on a 3D skeleton: move nodes of
// illegal tetrahedra until none is left (OOF3D's FixIllegal,
// doc/method_3.md section 9).
//
//   fix_illegal_3(skeleton, np) -> Fix_illegal_3_report
//
// The illegal elements (energy_3.h), in index order, are shuffled once with
// OOF3D's generator. Then, up to 222 passes (OOF3D's cap): for each element
// on the list (elements made illegal join its end), its four nodes in an
// order shuffled anew are each moved to the mean of their neighbours fixed
// in every coordinate the node is fixed in (smooth_3's trial position; the
// node's fixed coordinates kept), and the move is kept only if fewer of the
// node's elements are illegal than were on the list before. It stops when no
// element is illegal, or after a pass that kept no move (the next would keep
// none either). Unlike OOF3D, pinned nodes are not moved (OOF3D's FixIllegal
// moves them). The only 3D modifier meant for an illegal skeleton; it needs
// no volume, and leaves the elements around a moved node unmeasured
// (homogeneity and shape energy NaN, category -1; update_homogeneity_3
// measures them). Named parameters: random_seed (17, OOF3D's), visitor (started,
// progress after each pass, finished). Works on a copy swapped in at the end
// (the strong guarantee).
#ifndef PHASEMESH_FIX_ILLEGAL_3_H
#define PHASEMESH_FIX_ILLEGAL_3_H

#include <phasemesh/energy_3.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/node_mover_3.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/skeleton_3.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace phasemesh {

/// OOF3D's cap on the passes of Fix Illegal.
constexpr std::size_t max_fix_illegal_3_passes = 222;

/// What fix_illegal_3 did.
struct Fix_illegal_3_report {
  std::size_t illegal_before = 0;
  std::size_t remaining = 0; ///< illegal elements left
  std::size_t passes = 0;
  std::size_t moves = 0;     ///< node moves kept
};

namespace internal {
struct Fix_illegal_3_reads : Reads<CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};
} // namespace internal

/// Moves nodes of the illegal elements of `skeleton` (see the file comment).
template <class K, class NamedParameters = parameters::Default_named_parameters>
Fix_illegal_3_report fix_illegal_3(Skeleton_3<K>& skeleton, const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Fix_illegal_3_reads>(np);
  const unsigned int seed =
      parameters::choose_parameter(parameters::get_parameter(np, CGAL::internal_np::random_seed), 17u);
  auto visitor = internal::visitor_of(np);
  const char* name = "fix_illegal_3";
  internal::unwrap_visitor(visitor).started(name);
  Skeleton_3<K> work(skeleton);
  const internal::Node_neighbourhood_3<K> around(work);
  internal::Oof_random random(seed);
  auto illegal = [&](std::uint32_t e) { return internal::is_illegal_element_3(work, e); };
  Fix_illegal_3_report report;
  std::vector<std::uint32_t> list;
  std::vector<char> on_list(work.number_of_elements(), 0);
  for (std::uint32_t e = 0; e < work.number_of_elements(); ++e)
    if (illegal(e)) {
      list.push_back(e);
      on_list[e] = 1;
    }
  report.illegal_before = report.remaining = list.size();
  random.shuffle(list);
  // Moves node n to its neighbours' constrained mean if that leaves fewer of
  // its elements illegal than are on the list.
  auto smooth = [&](std::uint32_t n) {
    if (work.pinned(n) || work.mobility(n) == 7) return false;
    const auto old = work.point(n);
    const auto target = around.constrained_average(n, around.neighbours(n));
    work.move_node(n, target);
    if (work.point(n) == old) return false;
    const auto& elements = around.elements_of(n);
    std::size_t guilty = 0, still = 0;
    for (std::uint32_t e : elements) {
      guilty += on_list[e];
      still += illegal(e);
    }
    if (guilty <= still) {
      work.move_node(n, old);
      return false;
    }
    for (std::uint32_t e : elements) {
      // Its measures are out of date now (update_homogeneity_3 measures again).
      work.set_homogeneity(e, std::numeric_limits<double>::quiet_NaN());
      work.set_category(e, -1);
      work.set_shape_energy(e, std::numeric_limits<double>::quiet_NaN());
      const bool now = illegal(e);
      if (on_list[e] && !now) {
        on_list[e] = 0;
        --report.remaining;
      } else if (now && !on_list[e]) {
        on_list[e] = 1;
        list.push_back(e);
        ++report.remaining;
      }
    }
    return true;
  };
  while (report.remaining > 0 && report.passes < max_fix_illegal_3_passes) {
    ++report.passes;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < list.size(); ++i) { // the list grows as elements become illegal
      std::vector<int> corners = {0, 1, 2, 3};
      random.shuffle(corners);
      for (int c : corners) kept += smooth(work.element(list[i])[std::size_t(c)]);
    }
    report.moves += kept;
    internal::unwrap_visitor(visitor).progress(name, report.passes, max_fix_illegal_3_passes);
    if (kept == 0) break;
  }
  internal::unwrap_visitor(visitor).finished(name);
  skeleton.swap(work);
  return report;
}

} // namespace phasemesh

#endif // PHASEMESH_FIX_ILLEGAL_3_H
