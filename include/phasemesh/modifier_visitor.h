// phasemesh/modifier_visitor.h -- how modifiers report progress: through a
// visitor, never by printing.
//
// Every modifier (refine, anneal, smooth, snap_nodes, snap_anneal,
// fix_illegal_elements, split_quads, merge_triangles, swap_edges,
// rationalize) takes CGAL's `visitor` named parameter and calls
//   started(modifier)                 once, before any change;
//   progress(modifier, step, steps)   after each iteration or pass (steps is
//                                     the cap on iterations);
//   finished(modifier)                once, after the last change.
// `modifier` is the modifier's name ("anneal", ...). Modifier_visitor has all
// three as no-ops; a visitor derives from it and hides what it needs (the
// calls are resolved at compile time). Pass it by value, or as
// std::ref(visitor) to keep its state in your object. A visitor that throws
// stops the modifier, and the mesh is restored to what it was before the
// call (every modifier gives the strong guarantee, phasemesh/internal/
// rollback.h; property map handles must then be fetched again).
#ifndef PHASEMESH_MODIFIER_VISITOR_H
#define PHASEMESH_MODIFIER_VISITOR_H

#include <phasemesh/named_function_parameters.h>

#include <cstddef>
#include <functional>

namespace phasemesh {

/// The visitor modifiers use when none is given: it does nothing.
struct Modifier_visitor {
  void started(const char*) {}
  void progress(const char*, std::size_t, std::size_t) {}
  void finished(const char*) {}
};

namespace internal {

template <class T>
T& unwrap_visitor(T& v) {
  return v;
}
template <class T>
T& unwrap_visitor(std::reference_wrapper<T>& v) {
  return v.get();
}

/// The visitor of `np` (a copy, or the reference it wraps), or Modifier_visitor.
template <class NamedParameters>
auto visitor_of(const NamedParameters& np) {
  return parameters::choose_parameter(parameters::get_parameter(np, CGAL::internal_np::visitor), Modifier_visitor());
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_MODIFIER_VISITOR_H
