// test/test_named_parameters.cpp -- the compile test of
// phasemesh/named_function_parameters.h: phasemesh's names and CGAL's chain in
// any order, defaults are chosen when a name is absent, a CGAL function reads
// a phasemesh pack, and no name clashes with CGAL's.
#include "test_support.h"

#include <phasemesh/grid_skeleton.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/skeleton.h>
#include <phasemesh/smooth.h>

#include <CGAL/boost/graph/copy_face_graph.h>
#include <catch2/catch.hpp>

#include <type_traits>

namespace params = phasemesh::parameters;
using phasemesh::Arrangement;

namespace {

template <class NamedParameters = params::Default_named_parameters>
std::pair<Arrangement, unsigned> read_back(const NamedParameters& np = params::default_values()) {
  using params::choose_parameter;
  using params::get_parameter;
  // By value, never bound to const auto& (a temporary default would dangle).
  const Arrangement a =
      choose_parameter(get_parameter(np, phasemesh::internal_np::arrangement), Arrangement::moderate);
  const unsigned seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 17u);
  return {a, seed};
}

} // namespace

TEST_CASE("named parameters chain phasemesh's and CGAL's names in any order", "[named_parameters]") {
  CHECK(read_back() == std::pair<Arrangement, unsigned>{Arrangement::moderate, 17u});
  CHECK(read_back(params::arrangement(Arrangement::liberal)) ==
        std::pair<Arrangement, unsigned>{Arrangement::liberal, 17u});
  CHECK(read_back(params::random_seed(3u)) == std::pair<Arrangement, unsigned>{Arrangement::moderate, 3u});
  CHECK(read_back(params::random_seed(3u).arrangement(Arrangement::middling)) ==
        std::pair<Arrangement, unsigned>{Arrangement::middling, 3u});
  CHECK(read_back(params::arrangement(Arrangement::anarchic).verbose(true).random_seed(9u)) ==
        std::pair<Arrangement, unsigned>{Arrangement::anarchic, 9u});

  // Chaining keeps the phasemesh type, so phasemesh's names stay available.
  auto pack = params::random_seed(1u).number_of_iterations(4).element_shape(phasemesh::Element_shape::triangle);
  static_assert(std::is_base_of<CGAL::Named_function_parameters<phasemesh::Element_shape,
                                                                phasemesh::internal_np::element_shape_t,
                                                                std::remove_cv_t<decltype(params::random_seed(1u).number_of_iterations(4))>>,
                                decltype(pack)>::value,
                "a phasemesh pack is a CGAL pack");
  CHECK(params::get_parameter(pack, CGAL::internal_np::number_of_iterations) == 4);
  CHECK(params::is_default_parameter<decltype(pack), phasemesh::internal_np::arrangement_t>::value);
  CHECK_FALSE(params::is_default_parameter<decltype(pack), phasemesh::internal_np::element_shape_t>::value);
}

TEST_CASE("a CGAL function reads a phasemesh pack", "[named_parameters]") {
  using Mesh = phasemesh::Skeleton<phasemesh_test::Epick>;
  Mesh source, target;
  phasemesh::make_grid_skeleton(source, phasemesh::Domain{1, 1, 1, 1}, 2, 2);
  // CGAL's own names, given through phasemesh::parameters, reach CGAL.
  CGAL::copy_face_graph(source, target, params::vertex_point_map(get(CGAL::vertex_point, source)),
                        params::vertex_point_map(get(CGAL::vertex_point, target)));
  CHECK(target.number_of_faces() == 4);
}

TEST_CASE("the names a function reads: every pack's names are seen, of both kinds", "[named_parameters]") {
  // The compile-time check (phasemesh/internal/named_parameter_check.h) walks
  // a pack's names; that a name outside a function's list does not compile is
  // the compile-fail test compile_fail_unread_parameter.
  namespace pi = phasemesh::internal;
  namespace pn = phasemesh::internal_np;
  namespace cn = CGAL::internal_np;
  using Mixed = decltype(phasemesh::parameters::random_seed(7).delta(2.0).geom_traits(phasemesh_test::Epick()));
  static_assert(std::is_same<pi::Pack_tags<Mixed>::type, pi::Tag_list<cn::geom_traits_t, pn::delta_t, cn::random_seed_t>>::value);
  using Cgal_only = decltype(CGAL::parameters::random_seed(7).number_of_iterations(2));
  static_assert(std::is_same<pi::Pack_tags<Cgal_only>::type, pi::Tag_list<cn::number_of_iterations_t, cn::random_seed_t>>::value);
  static_assert(std::is_same<pi::Pack_tags<phasemesh::parameters::Default_named_parameters>::type, pi::Tag_list<cn::all_default_t>>::value);
  using Reads = pi::Reads<pn::delta_t, cn::random_seed_t>;
  static_assert(Reads::has<pn::delta_t>() && Reads::has<cn::random_seed_t>() && !Reads::has<pn::alpha_t>());
  static_assert(Reads::has<cn::geom_traits_t>() && Reads::has<cn::all_default_t>()); // read by all
  CHECK(pi::check_named_parameters<Reads>(phasemesh::parameters::random_seed(7).delta(2.0)));
  CHECK(pi::check_named_parameters<pi::Smooth_reads>(CGAL::parameters::random_seed(7)));
}
