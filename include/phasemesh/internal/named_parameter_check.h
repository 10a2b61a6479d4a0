// phasemesh/internal/named_parameter_check.h -- the compile-time check that
// a function reads every named parameter it is given. Not documented API;
// doc/named_parameters.md lists what each function reads.
//
// A name that a function does not read would otherwise be dropped without a
// word: smooth(mesh, runs, number_of_iterations(50).delta(3)) would run
// Smooth's 5 iterations and ignore both. Each public function that takes
// named parameters says which names it reads, as a `Reads` list, and calls
// check_named_parameters<Its_reads>(np) first; a name outside the list stops
// the compilation with a static_assert whose instantiation names the
// function's list and the parameter's tag:
//
//   error: static assertion failed: phasemesh: a named parameter that this
//   function does not read ...
//   ... Unread_named_parameter<phasemesh::internal::Smooth_reads,
//       phasemesh::internal_np::delta_t> ...
//
// geom_traits (every function) and CGAL's empty pack are always accepted.
// Packs of both kinds are walked: phasemesh's and CGAL's (a chain started in
// CGAL::parameters). Inside phasemesh, an algorithm calls another's internal
// worker, or builds a pack of the other's names only, so the check holds the
// user's pack alone.
#ifndef PHASEMESH_INTERNAL_NAMED_PARAMETER_CHECK_H
#define PHASEMESH_INTERNAL_NAMED_PARAMETER_CHECK_H

#include <phasemesh/named_function_parameters.h>

#include <type_traits>

namespace phasemesh {
namespace internal {

/// The names a function reads (their tags).
template <class... Tags>
struct Reads {
  template <class Tag>
  static constexpr bool has() {
    return std::is_same<Tag, CGAL::internal_np::geom_traits_t>::value ||
           std::is_same<Tag, CGAL::internal_np::all_default_t>::value || (std::is_same<Tag, Tags>::value || ...);
  }
};

template <class...>
struct Tag_list {};

/// The tags of a named-parameter pack, as a Tag_list (empty for a type that
/// is not a pack).
template <class Pack, class... Found>
struct Pack_tags {
  using type = Tag_list<Found...>;
};
template <class T, class Tag, class Base, class... Found>
struct Pack_tags<CGAL::Named_function_parameters<T, Tag, Base>, Found...> : Pack_tags<Base, Found..., Tag> {};
template <class T, class Tag, class Base, class... Found>
struct Pack_tags<phasemesh::Named_function_parameters<T, Tag, Base>, Found...> : Pack_tags<Base, Found..., Tag> {};

template <class...>
constexpr bool always_false = false;

/// Instantiated with read = false for a name `Function` does not read.
template <class Function, class Tag, bool read = Function::template has<Tag>()>
struct Unread_named_parameter {
  static constexpr bool value = true;
};
template <class Function, class Tag>
struct Unread_named_parameter<Function, Tag, false> {
  static_assert(always_false<Function, Tag>,
                "phasemesh: a named parameter that this function does not read was given (it would be ignored). "
                "The instantiation of Unread_named_parameter<Function, Tag> names the function's reads and the "
                "parameter's tag; doc/named_parameters.md lists the names each function reads.");
  static constexpr bool value = false;
};

template <class Function, class... Tags>
constexpr bool check_tags(Tag_list<Tags...>) {
  return (Unread_named_parameter<Function, Tags>::value && ... && true);
}

/// Stops the compilation if `np` holds a name that `Function` (a Reads
/// list) does not read.
template <class Function, class NamedParameters>
constexpr bool check_named_parameters(const NamedParameters&) {
  return check_tags<Function>(typename Pack_tags<NamedParameters>::type());
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_NAMED_PARAMETER_CHECK_H
