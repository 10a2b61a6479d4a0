// phasemesh/mesh_image.h -- the image mesh: the finite-element mesh of a label
// image with the fewest elements we know how to make at a homogeneity
// target, with no triangle angle below a floor (phasemesh's own method, not
// OOF2's; doc/mesh_image.md explains each stage and why).
//
//   mesh_image(mesh, runs, np) -> Mesh_image_report
//   mesh_image(mesh, image, np)   (any ImageSamplingTraits model)
//
// Replaces the content of `mesh` with a skeleton (triangles and quads, the
// property maps of phasemesh/skeleton.h filled in) made in these stages:
// 1. "boundaries": the pixels' phase boundaries, cleaned and simplified
//    within an area budget of (1 - homogeneity) times the image's area:
//    small components are given to their neighbours, then chain nodes are
//    removed cheapest first, with the topology of the boundaries kept and no
//    angle below 60 degrees between boundary segments; the share of the
//    budget the cleaning gets follows the price per node at which the
//    simplification stops
//    (internal/mesh_image/pixel_boundaries.h, boundary_simplification.h);
// 2. "triangulate": the simplified boundaries as constraints of CGAL Mesh_2's
//    Delaunay refinement at the angle floor; under a size bound, the inside
//    is first filled with a grid of square quads (whose lines follow the long
//    axis-parallel boundaries) and a triangular lattice around them
//    (internal/mesh_image/quality_triangulation.h);
// 3. "optimize": edge collapses, flips and smoothing that never go below the
//    angle floor or above the size bound (internal/mesh_image/
//    mesh_optimization.h);
// 4. "quads" (skipped without quads): more rounds of stage 3 in which a
//    collapse may make triangles below the floor that it joins at once into
//    quads with every angle within [30, 150] degrees (fewer nodes: a band of
//    quads and triangles grades faster than triangles alone), then the
//    remaining pairs of triangles joined into such quads.
// Every element lies inside one region of the simplified boundaries, so the
// homogeneity index is at least 1 - (the pixels the boundaries moved) /
// (the image's pixels) >= the target (less homogeneity_tolerance, the
// round-off of the index's sum). When the index comes out well above
// the target (the budget's bound is conservative), the boundaries are traced
// again with a larger budget; if they save enough nodes to pay for a second
// mesh (6 triangles-equivalent a node, more than 2 % of the first mesh), the
// other stages run again too, and the mesh with fewer triangles-equivalent
// that still meets the target is kept.
//
// Named parameters:
// - homogeneity: double in (0, 1], the homogeneity index the mesh reaches
//   at least; default 0.99;
// - min_angle: double in (0, 20.5], degrees, the smallest triangle angle;
//   default 20 (Delaunay refinement is proven to end up to 20.7 degrees);
// - max_size: double > 0, the longest element edge, in `units`; default:
//   no bound;
// - quads: bool, whether the mesh may have quads; default true;
// - units: Units::pixel (default: the smaller side of a pixel),
//   Units::physical or Units::fractional, for max_size;
// - random_seed: unsigned int, default 0: the order in which smoothing visits
//   the nodes; the same seed gives the same mesh;
// - periodicity: Periodicity::none (default), x, y or xy: the mesh is
//   periodic (phasemesh/periodicity.h): each node on a periodic side has
//   its image on the opposite side (the boundaries' nodes there are given
//   to both sides, and refinement runs again until the points it puts on the
//   sides match), and the optimizer leaves the sides' nodes where they are;
// - visitor: a model of Mesh_image_visitor (default: none); it gets
//   stage(Mesh_image_stage, mesh) after each stage, with the mesh so far,
//   and the homogeneity index of that mesh; these measurements are not
//   counted in `seconds`;
// - geom_traits.
//
// Throws Invalid_parameter, leaving `mesh` untouched, for a homogeneity
// outside (0, 1], an angle outside (0, 20.5], a max_size that is not finite
// and positive or would make more than max_image_mesh_elements elements. The
// mesh is built aside and moved into `mesh` at the end, so `mesh` is also
// untouched if a stage (or the visitor) throws.
#ifndef PHASEMESH_MESH_IMAGE_H
#define PHASEMESH_MESH_IMAGE_H

#include <phasemesh/category_runs.h>
#include <phasemesh/concepts.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/mesh_image/mesh_optimization.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/modifier_visitor.h>
#include <phasemesh/named_function_parameters.h>
#include <phasemesh/periodicity.h>
#include <phasemesh/skeleton.h>
#include <phasemesh/skeleton_statistics.h>
#include <phasemesh/units.h>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace phasemesh {

/// The most elements a max_size may ask mesh_image for (an estimate from
/// the image's area); a smaller max_size is refused.
constexpr double max_image_mesh_elements = double(1 << 24);

/// How far below the target mesh_image's homogeneity index may come out: the
/// round-off of the index's sum over the elements (at a target of 1 every
/// element has homogeneity 1, and the sum may still miss 1 by a few ulps).
constexpr double homogeneity_tolerance = 1e-12;

/// What mesh_image reports after each stage.
struct Mesh_image_stage {
  std::string name;    ///< "boundaries", "triangulate", "optimize", "quads"
  std::size_t run = 1; ///< 1, or 2 for the run with a larger budget (which may stop after its boundaries)
  std::size_t nodes = 0, elements = 0;
  double homogeneity_index = std::numeric_limits<double>::quiet_NaN(); ///< measured only for a visitor
  double seconds = 0;
};

/// The visitor of mesh_image: stage(report, mesh) after each stage, with the
/// mesh as it is then (for "boundaries", a mesh without elements whose
/// nodes are the boundary nodes). Derive from it and hide what you need.
struct Mesh_image_visitor : Modifier_visitor {
  template <class Mesh>
  void stage(const Mesh_image_stage&, const Mesh&) {}
};

/// What mesh_image did.
struct Mesh_image_report {
  std::vector<Mesh_image_stage> stages;
  double homogeneity_index = 0; ///< of the mesh returned
  double area_budget = 0;       ///< pixels the boundaries were allowed to move, in the run kept
  std::size_t boundary_nodes = 0; ///< after simplification, in the run kept
  std::size_t runs = 1;         ///< 2 when a run with a larger budget was meshed too
  double seconds = 0;           ///< all the stages and measurements of the runs
};

namespace internal {
namespace mesh_image {

/// The resolved parameters of mesh_image, in the frame of the working mesh:
/// pixel corners scaled so that a pixel is ax x ay with min(ax, ay) = 1.
struct Settings {
  double homogeneity = 0.99;
  double min_angle = 20;
  double max_size = 0; ///< frame units; 0: none
  bool quads = true;
  unsigned int seed = 0;
  Periodicity periodicity = Periodicity::none;
  double ax = 1, ay = 1, width = 1, height = 1; ///< frame
  double unit = 1; ///< physical length of one frame unit
};

/// The boundary nodes as a mesh without faces, in physical coordinates (what
/// the visitor sees of the "boundaries" stage).
template <class Mesh>
Mesh boundary_node_mesh(const Boundary_segments& b, const Domain& domain) {
  using FT = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::FT;
  Mesh m;
  for (const Corner& c : b.nodes)
    m.add_vertex(typename Mesh::Point(FT(double(c.x)) * FT(domain.width) / FT(double(domain.pixels_x)),
                                      FT(double(c.y)) * FT(domain.height) / FT(double(domain.pixels_y))));
  return m;
}

/// The working mesh as a skeleton: physical coordinates (the sides exactly
/// on 0 and the domain's width and height), mobility assigned, periodic as
/// the settings say (the working mesh's periodic sides match: a point of one
/// side and its image have the same coordinate along them, and so the same
/// physical one).
template <class Mesh>
Mesh to_skeleton(const Work_mesh& w, const Settings& s, const Domain& domain) {
  using FT = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::FT;
  Mesh out;
  out.reserve(w.number_of_vertices(), w.number_of_edges(), w.number_of_faces());
  std::unordered_map<std::uint32_t, typename Mesh::Vertex_index> id;
  id.reserve(w.number_of_vertices());
  auto coordinate = [&](double v, double extent_frame, double extent, double pixel, std::size_t pixels) -> FT {
    if (v == 0) return FT(0);
    if (v == extent_frame) return FT(extent);
    const double corner = v / pixel; // a pixel corner keeps an exact coordinate
    if (corner == std::floor(corner)) return FT(corner) * FT(extent) / FT(double(pixels));
    return FT(v * s.unit);
  };
  for (auto v : w.vertices()) {
    const auto& p = w.point(v);
    id[std::uint32_t(v)] = out.add_vertex(typename Mesh::Point(
        coordinate(p.x(), s.width, domain.width, s.ax, domain.pixels_x),
        coordinate(p.y(), s.height, domain.height, s.ay, domain.pixels_y)));
  }
  std::vector<typename Mesh::Vertex_index> corners;
  for (auto f : w.faces()) {
    corners.clear();
    for (auto v : CGAL::vertices_around_face(w.halfedge(f), w)) corners.push_back(id[std::uint32_t(v)]);
    out.add_face(corners);
  }
  assign_boundary_mobility(out, domain);
  set_periodicity(out, s.periodicity);
  return out;
}

} // namespace mesh_image
} // namespace internal

namespace internal {

template <class Mesh, class NamedParameters>
Mesh_image_report mesh_image_worker(Mesh& mesh, const Category_runs& runs,
                             const NamedParameters& np) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Clock = std::chrono::steady_clock;
  namespace mi = internal::mesh_image;

  const Domain& domain = runs.domain();
  mi::Settings s;
  s.homogeneity = choose_parameter(get_parameter(np, internal_np::homogeneity), 0.99);
  s.min_angle = choose_parameter(get_parameter(np, internal_np::min_angle), 20.0);
  const double max_size = choose_parameter(get_parameter(np, internal_np::max_size), std::numeric_limits<double>::infinity());
  s.quads = choose_parameter(get_parameter(np, internal_np::quads), true);
  const Units units = choose_parameter(get_parameter(np, internal_np::units), Units::pixel);
  s.seed = static_cast<unsigned int>(choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u));
  s.periodicity = choose_parameter(get_parameter(np, internal_np::periodicity), Periodicity::none);
  constexpr bool measure = !parameters::is_default_parameter<NamedParameters, CGAL::internal_np::visitor_t>::value;
  auto visitor = choose_parameter(get_parameter(np, CGAL::internal_np::visitor), Mesh_image_visitor());

  if (!(s.homogeneity > 0 && s.homogeneity <= 1)) throw Invalid_parameter("the homogeneity must be in (0, 1]");
  if (!(s.min_angle > 0 && s.min_angle <= 20.5))
    throw Invalid_parameter("min_angle must be in (0, 20.5] degrees (Delaunay refinement is proven to end only up to "
                            "20.7 degrees)");
  if (!(max_size > 0) || std::isnan(max_size)) throw Invalid_parameter("max_size must be > 0");
  // The frame: pixel corners scaled so that the smaller side of a pixel is 1.
  const double sx = domain.pixel_width(), sy = domain.pixel_height(), pixel = std::min(sx, sy);
  s.ax = sx / pixel;
  s.ay = sy / pixel;
  s.width = double(domain.pixels_x) * s.ax;
  s.height = double(domain.pixels_y) * s.ay;
  s.unit = pixel;
  if (std::isfinite(max_size)) {
    s.max_size = max_size / extent_in(domain, units).pixel;
    const double estimate = 2.5 * s.width * s.height / (s.max_size * s.max_size);
    if (!(estimate <= max_image_mesh_elements))
      throw Invalid_parameter("max_size " + std::to_string(max_size) + " would make about " +
                              std::to_string(std::llround(estimate)) + " elements, more than the limit of " +
                              std::to_string(std::llround(max_image_mesh_elements)));
  }

  Mesh_image_report report;
  const auto started = Clock::now();
  double visiting = 0; // the visitor's measurements and calls
  const mi::Run_grid labels = mi::run_grid(runs);
  const double pixels = double(labels.width) * double(labels.height);
  // (components up to the largest budget a run may get: 4 times the first)
  const mi::Small_components components(labels, std::min(pixels / 2, 4 * (1 - s.homogeneity) * pixels));

  const double first_share = 0.1, speck_weight = 2.0;
  struct Run {
    Mesh mesh;
    mi::Boundary_segments boundary;
    double homogeneity_index = 0, budget = 0;
    std::size_t triangles_equivalent = 0, boundary_nodes = 0;
    std::vector<Mesh_image_stage> stages;
  };
  // A stage's report, with the visitor's call and measurements left out of
  // the time.
  auto clock = Clock::now();
  auto finish = [&](Run& r, const char* name, std::size_t number, const Mesh* so_far, std::size_t nodes,
                    std::size_t elements) {
    Mesh_image_stage stage;
    stage.name = name;
    stage.run = number;
    stage.nodes = nodes;
    stage.elements = elements;
    const auto now = Clock::now();
    stage.seconds = std::chrono::duration<double>(now - clock).count();
    if constexpr (measure) {
      if (elements > 0) stage.homogeneity_index = skeleton_statistics(*so_far, runs).homogeneity_index;
      internal::unwrap_visitor(visitor).stage(stage, *so_far);
    }
    r.stages.push_back(stage);
    clock = Clock::now();
    visiting += std::chrono::duration<double>(clock - now).count();
  };
  // 1. Boundaries: cleaning, then simplification with what is left; the
  // cleaning's share follows the price at which the simplification stops.
  auto trace = [&](double budget, std::size_t number) {
    Run r;
    r.budget = budget;
    clock = Clock::now();
    double share = first_share;
    mi::Run_grid previous;
    for (int round = 0; round < 3; ++round) {
      std::size_t changed = 0;
      mi::Run_grid clean = components.clean(budget * share, changed);
      // The same cleaning as the round before gives the same boundaries and
      // the same next share: that round's result stands.
      if (round > 0 && clean == previous) break;
      const mi::Boundary_chains chains = mi::trace_boundaries(clean);
      mi::Boundary_simplifier simplifier(chains, 60, s.ax, s.ay);
      r.boundary = simplifier.simplify(std::max(0.0, budget - double(changed)), 5);
      mi::match_periodic_sides(r.boundary, long(labels.width), long(labels.height), periodic_in_x(s.periodicity),
                               periodic_in_y(s.periodicity));
      const double unspent = budget - double(changed) - r.boundary.area_error;
      // Cleaning and simplification should stop at the same price per node:
      // the components at most `speck_weight` times the simplification's
      // last price get their share (a speck costs more triangles per node
      // than a node of a chain), and what simplification leaves unspent.
      const double wanted = components.area_priced_at_most(speck_weight * r.boundary.marginal_price) +
                            (unspent > 0.25 * budget ? 0.9 * unspent : 0);
      const double next = std::min(0.9, std::max(first_share, wanted / std::max(budget, 1.0)));
      if (budget <= 0 || std::abs(next - share) < 0.05) break;
      share = next;
      previous = std::move(clean);
    }
    r.boundary_nodes = r.boundary.nodes.size();
    if constexpr (measure) {
      const Mesh nodes = mi::boundary_node_mesh<Mesh>(r.boundary, domain);
      finish(r, "boundaries", number, &nodes, r.boundary.nodes.size(), 0);
    } else {
      finish(r, "boundaries", number, nullptr, r.boundary.nodes.size(), 0);
    }
    return r;
  };
  // 2.-4. The mesh of a run's boundaries.
  auto build = [&](Run& r, std::size_t number) {
    mi::Triangulation_options options;
    options.min_angle_deg = s.min_angle;
    options.max_size = s.max_size;
    options.quads = s.quads;
    options.ax = s.ax;
    options.ay = s.ay;
    options.periodic_x = periodic_in_x(s.periodicity);
    options.periodic_y = periodic_in_y(s.periodicity);
    mi::Working_mesh work = mi::build_working_mesh(r.boundary, s.width, s.height, options);
    auto stage_mesh = [&](const char* name) {
      if constexpr (measure) {
        const auto converting = Clock::now();
        const Mesh so_far = mi::to_skeleton<Mesh>(work.mesh, s, domain);
        const double conversion = std::chrono::duration<double>(Clock::now() - converting).count();
        visiting += conversion;
        clock += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(conversion));
        finish(r, name, number, &so_far, work.mesh.number_of_vertices(), work.mesh.number_of_faces());
      } else {
        finish(r, name, number, nullptr, work.mesh.number_of_vertices(), work.mesh.number_of_faces());
      }
    };
    stage_mesh("triangulate");
    mi::Mesh_optimizer optimizer(work, s.min_angle, s.max_size, s.seed);
    optimizer.run(4);
    stage_mesh("optimize");
    if (s.quads) {
      optimizer.run_with_quads(3);
      optimizer.recombine(30, 150);
      stage_mesh("quads");
    }
    r.mesh = mi::to_skeleton<Mesh>(work.mesh, s, domain);
    const std::vector<Element_measure> measures = measure_elements(r.mesh, runs);
    assign_element_measures(r.mesh, measures);
    const Skeleton_statistics statistics = statistics_of(r.mesh, measures, domain);
    r.homogeneity_index = statistics.homogeneity_index;
    r.triangles_equivalent = statistics.triangles + 2 * statistics.quads;
  };
  auto run = [&](double budget, std::size_t number) {
    Run r = trace(budget, number);
    build(r, number);
    return r;
  };

  const double target = s.homogeneity;
  double budget = (1 - target) * pixels;
  Run best = run(budget, 1);
  // The bound of the area error is an upper bound: the index cannot fall
  // below the target but by round-off, which a smaller budget removes.
  const double floor = target - homogeneity_tolerance;
  for (int k = 0; k < 3 && best.homogeneity_index < floor && budget > 0; ++k) best = run(budget *= 0.5, 1);
  if (best.homogeneity_index < floor && budget > 0) best = run(budget = 0, 1);
  // Spend what the bound left unspent once, if the larger budget's
  // boundaries save enough nodes to pay for a second mesh: a boundary node
  // costs a few triangles around it (about 3.5 on ellipses968 under a size
  // bound), so fewer than 2 % of the elements' worth of nodes saved (at 6
  // triangles-equivalent a node) is not worth meshing again.
  const double slack = best.homogeneity_index - target;
  if (budget > 0 && slack > 0.2 * (1 - target)) {
    Run second = trace(budget * std::min(4.0, 0.97 * (1 - target) / (1 - best.homogeneity_index)), 2);
    const double saved = 6.0 * (double(best.boundary_nodes) - double(second.boundary_nodes));
    if (saved > 0.02 * double(best.triangles_equivalent)) {
      build(second, 2);
      report.runs = 2;
    }
    if (report.runs == 2 && second.homogeneity_index >= floor &&
        second.triangles_equivalent < best.triangles_equivalent) {
      best.stages.insert(best.stages.end(), second.stages.begin(), second.stages.end());
      second.stages = std::move(best.stages);
      best = std::move(second);
    } else {
      best.stages.insert(best.stages.end(), second.stages.begin(), second.stages.end());
    }
  }
  report.stages = std::move(best.stages);
  report.homogeneity_index = best.homogeneity_index;
  report.area_budget = best.budget;
  report.boundary_nodes = best.boundary_nodes;
  report.seconds = std::chrono::duration<double>(Clock::now() - started).count() - visiting;
  mesh = std::move(best.mesh);
  return report;
}

} // namespace internal

namespace internal {
/// The named parameters mesh_image reads (doc/named_parameters.md).
struct Mesh_image_reads : Reads<internal_np::homogeneity_t, internal_np::min_angle_t, internal_np::max_size_t,
            internal_np::quads_t, internal_np::units_t, internal_np::periodicity_t,
            CGAL::internal_np::random_seed_t, CGAL::internal_np::visitor_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Mesh_image_report mesh_image(Mesh& mesh, const Category_runs& runs,
                             const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Mesh_image_reads>(np);
  if constexpr (check_skeleton_mesh<Mesh>()) return internal::mesh_image_worker(mesh, runs, np);
  else return Mesh_image_report();
}

/// mesh_image over an image: the same, with Category_runs(image).
template <class Mesh, class ImageSamplingTraits, class NamedParameters = parameters::Default_named_parameters,
          class = std::enable_if_t<!std::is_same<ImageSamplingTraits, Category_runs>::value>>
Mesh_image_report mesh_image(Mesh& mesh, const ImageSamplingTraits& image,
                             const NamedParameters& np = parameters::default_values()) {
  if constexpr (check_skeleton_mesh<Mesh>()) return mesh_image(mesh, Category_runs(image), np);
  else return Mesh_image_report();
}

} // namespace phasemesh

#endif // PHASEMESH_MESH_IMAGE_H
