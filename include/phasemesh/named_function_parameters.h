// phasemesh/named_function_parameters.h -- named parameters for phasemesh's
// algorithms: CGAL's mechanism, with phasemesh's own names added.
//
// A named-parameter pack is built with the functions of phasemesh::parameters
// and chained with '.':
//
//   phasemesh::make_grid_skeleton(mesh, domain, 8, 8,
//       phasemesh::parameters::element_shape(phasemesh::Element_shape::triangle)
//                                 .arrangement(phasemesh::Arrangement::moderate)
//                                 .random_seed(42));
//
// phasemesh::Named_function_parameters derives from
// CGAL::Named_function_parameters, so every CGAL function that reads a
// parameter (CGAL::parameters::get_parameter, choose_parameter,
// is_default_parameter) reads ours too. Each of its chaining members, CGAL's
// names (random_seed, number_of_iterations, visitor, geom_traits,
// vertex_point_map, ...) as well as phasemesh's (the list in
// phasemesh/internal/parameters_interface.h), returns the phasemesh type, so a
// chain may mix both kinds of names in any order.
//
// Pitfalls this header is built around (see doc/named_parameters.md):
// - A name CGAL already has is never redefined here: its tag is CGAL's.
// - Store the result of choose_parameter by value; binding it to const auto&
//   may dangle when the default is a temporary.
// - Inside phasemesh's algorithms, a CGAL function is called with a fresh
//   CGAL pack built from resolved values, never with the user's pack.
#ifndef PHASEMESH_NAMED_FUNCTION_PARAMETERS_H
#define PHASEMESH_NAMED_FUNCTION_PARAMETERS_H

#include <CGAL/Named_function_parameters.h>

namespace phasemesh {
namespace internal_np {

#define PHASEMESH_add_named_parameter(X, Y, Z) enum X { Y };
#include <phasemesh/internal/parameters_interface.h>
#undef PHASEMESH_add_named_parameter

} // namespace internal_np

/// A pack of named parameters: the value `v` of the parameter `Tag`, followed
/// by the rest of the pack `Base`. Build it with phasemesh::parameters.
template <typename T, typename Tag, typename Base = CGAL::internal_np::No_property>
struct Named_function_parameters : CGAL::Named_function_parameters<T, Tag, Base> {
  using Cgal_pack = CGAL::Named_function_parameters<T, Tag, Base>;
  using self = Named_function_parameters<T, Tag, Base>;

  Named_function_parameters() : Cgal_pack() {}
  explicit Named_function_parameters(const T& v) : Cgal_pack(v) {}
  Named_function_parameters(const T& v, const Base& b) : Cgal_pack(v, b) {}

#define CGAL_add_named_parameter(X, Y, Z)                                          \
  template <typename K>                                                            \
  Named_function_parameters<K, CGAL::internal_np::X, self> Z(const K& k) const {    \
    return Named_function_parameters<K, CGAL::internal_np::X, self>(k, *this);      \
  }
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter

#define PHASEMESH_add_named_parameter(X, Y, Z)                                     \
  template <typename K>                                                            \
  Named_function_parameters<K, internal_np::X, self> Z(const K& k) const {          \
    return Named_function_parameters<K, internal_np::X, self>(k, *this);            \
  }
#include <phasemesh/internal/parameters_interface.h>
#undef PHASEMESH_add_named_parameter
};

namespace parameters {

/// The empty pack: every parameter takes its default.
using Default_named_parameters =
    Named_function_parameters<bool, CGAL::internal_np::all_default_t>;

inline Default_named_parameters default_values() { return Default_named_parameters(); }

#define CGAL_add_named_parameter(X, Y, Z)                                          \
  template <typename K>                                                            \
  Named_function_parameters<K, CGAL::internal_np::X> Z(const K& p) {                \
    return Named_function_parameters<K, CGAL::internal_np::X>(p);                   \
  }
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter

#define PHASEMESH_add_named_parameter(X, Y, Z)                                     \
  template <typename K>                                                            \
  Named_function_parameters<K, internal_np::X> Z(const K& p) {                      \
    return Named_function_parameters<K, internal_np::X>(p);                         \
  }
#include <phasemesh/internal/parameters_interface.h>
#undef PHASEMESH_add_named_parameter

using CGAL::parameters::choose_parameter;
using CGAL::parameters::get_parameter;
using CGAL::parameters::get_parameter_reference;
using CGAL::parameters::is_default_parameter;

} // namespace parameters
} // namespace phasemesh

#endif // PHASEMESH_NAMED_FUNCTION_PARAMETERS_H
