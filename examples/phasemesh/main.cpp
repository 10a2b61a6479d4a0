// examples/phasemesh/main.cpp -- the phasemesh command-line tool.
//
//   phasemesh SUBCOMMAND [options]     (phasemesh --help lists them)
//
// Conventions every subcommand keeps: -o FILE may repeat and its extension
// picks the format; on success one JSON object is printed on one line (nodes,
// elements, triangles, quads, illegal, homogeneity_index, mean_shape_energy,
// max_shape_energy, min_angle_deg, max_angle_deg, below_0.9, and seconds spent
// meshing); on bad input the tool exits with status 1 (2 for bad options) and
// a one-line reason on stderr, and writes no file.
#include "commands_3.h"
#include "tool.h"

#include <phasemesh/auto_skeleton.h>
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/groups.h>
#include <phasemesh/mesh_image.h>
#include <phasemesh/anneal.h>
#include <phasemesh/fix_illegal_elements.h>
#include <phasemesh/refine.h>
#include <phasemesh/relax.h>
#include <phasemesh/smooth.h>
#include <phasemesh/snap_anneal.h>
#include <phasemesh/snap_nodes.h>
#include <phasemesh/merge_triangles.h>
#include <phasemesh/rationalize.h>
#include <phasemesh/split_quads.h>
#include <phasemesh/swap_edges.h>
#include <phasemesh/version.h>

#include <phasemesh/io/skeleton_json.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <cstdio>
#include <iostream>
#include <map>
#include <unistd.h>

namespace {

using namespace phasemesh_tool;

int fail(const std::string& reason, int status) {
  std::string line = reason;
  std::replace(line.begin(), line.end(), '\n', ' ');
  std::cerr << "phasemesh: error: " << line << '\n';
  return status;
}

/// The file a --targets selected...:FILE names, or "".
std::string selection_file(const std::string& targets) {
  const std::size_t colon = targets.find(':');
  return colon != std::string::npos && targets.compare(0, 8, "selected") == 0 ? targets.substr(colon + 1) : "";
}

/// The Units named by --units.
phasemesh::Units units_of(const std::string& units) {
  if (units == "pixel") return phasemesh::Units::pixel;
  if (units == "physical") return phasemesh::Units::physical;
  if (units == "fractional") return phasemesh::Units::fractional;
  throw phasemesh::Invalid_parameter("unknown --units '" + units + "': use pixel, physical or fractional");
}

/// --periodic: "" (none), x, y or xy.
phasemesh::Periodicity periodicity_of(const std::string& periodic) {
  if (periodic.empty()) return phasemesh::Periodicity::none;
  if (periodic == "x") return phasemesh::Periodicity::x;
  if (periodic == "y") return phasemesh::Periodicity::y;
  if (periodic == "xy") return phasemesh::Periodicity::xy;
  throw phasemesh::Invalid_parameter("unknown periodicity '" + periodic + "': use x, y or xy");
}

const char* const periodic_help = "make the skeleton periodic: x (left-right), y (top-bottom) or xy (both); the "
                                  "nodes of opposite sides are partners (doc/periodicity.md)";

struct Grid_command {
  Image_options image;
  Outputs outputs{{"json", "vtu", "svg", "png", "msh", "inp"}};
  Picture_options picture;
  std::size_t nx = 0, ny = 0;
  std::string triangles, periodic;

  void add_to(CLI::App& app) {
    auto* c = app.add_subcommand("grid", "a regular grid skeleton of quads or triangles");
    image.add_to(*c, true);
    c->add_option("--nx", nx, "number of elements along x")->required();
    c->add_option("--ny", ny, "number of elements along y")->required();
    c->add_option("--triangles", triangles,
                  "triangles instead of quads, cut by this arrangement: conservative, liberal, "
                  "moderate, middling or anarchic");
    c->add_option("--periodic", periodic, periodic_help);
    outputs.add_to(*c);
    picture.add_to(*c);
    c->callback([this] { run(); });
  }

  void run() {
    const phasemesh::Svg_options svg = picture.svg();
    static const std::map<std::string, phasemesh::Arrangement> arrangements{
        {"conservative", phasemesh::Arrangement::conservative},
        {"liberal", phasemesh::Arrangement::liberal},
        {"moderate", phasemesh::Arrangement::moderate},
        {"middling", phasemesh::Arrangement::middling},
        {"anarchic", phasemesh::Arrangement::anarchic}};
    outputs.check({image.path});
    phasemesh::Arrangement arrangement = phasemesh::Arrangement::moderate;
    if (!triangles.empty()) {
      const auto found = arrangements.find(triangles);
      if (found == arrangements.end())
        throw phasemesh::Invalid_parameter(
            "unknown arrangement '" + triangles +
            "': use conservative, liberal, moderate, middling or anarchic");
      arrangement = found->second;
    }
    const phasemesh::Periodicity periodicity = periodicity_of(periodic);
    const phasemesh::Label_image labels = image.read();
    const auto start = std::chrono::steady_clock::now();
    Mesh mesh;
    namespace np = phasemesh::parameters;
    phasemesh::make_grid_skeleton(mesh, phasemesh::domain_of(labels), nx, ny,
                                  np::element_shape(triangles.empty()
                                                        ? phasemesh::Element_shape::quadrilateral
                                                        : phasemesh::Element_shape::triangle)
                                      .arrangement(arrangement)
                                      .periodicity(periodicity));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto measures = measure(mesh, phasemesh::Category_runs(labels));
    outputs.write([&](const std::string& extension, std::ostream& out) {
      write_mesh(extension, out, mesh, labels, svg);
    });
    std::cout << summary(mesh, measures, phasemesh::domain_of(labels), seconds).dump() << std::endl;
  }
};

/// Prints one line per step of auto_skeleton on stderr.
/// Prints one line per step of auto_skeleton on stderr (when `show`) and
/// keeps a picture of each step (when `pictures`).
struct Progress_visitor : phasemesh::Auto_skeleton_visitor {
  bool show = false;
  bool pictures = false;
  const phasemesh::Label_image* image = nullptr;
  const phasemesh::Category_runs* runs = nullptr;
  phasemesh::Svg_options svg;
  std::vector<std::pair<std::string, std::string>> pngs; // file name, PNG bytes

  void step(const phasemesh::Auto_step& s, const Mesh& mesh) {
    if (show)
      std::fprintf(stderr, "phasemesh: %-12s %8zu elements  homogeneity index %.4f  %.3f s\n", s.name.c_str(),
                   s.elements, s.homogeneity_index, s.seconds);
    if (pictures) {
      std::ostringstream out;
      if (svg.fill == phasemesh::Svg_fill::pixels) {
        phasemesh::write_png(out, mesh, *image, svg);
      } else { // the fills need the element measures of this step
        Mesh measured = mesh;
        measure(measured, *runs);
        phasemesh::write_png(out, measured, *image, svg);
      }
      std::string name = s.name;
      std::replace(name.begin(), name.end(), ' ', '-');
      char number[8];
      std::snprintf(number, sizeof(number), "%02zu", pngs.size() + 1);
      pngs.emplace_back(std::string(number) + "-" + name + ".png", out.str());
    }
  }
};

struct Auto_command {
  Image_options image;
  Outputs outputs{{"json", "vtu", "svg", "png", "msh", "inp"}};
  Picture_options picture;
  std::optional<double> maxscale, minscale;
  double threshold = 0.9;
  std::string units = "pixel";
  unsigned int seed = 0;
  std::string progress = "auto";
  std::string step_pictures, periodic;

  void add_to(CLI::App& app) {
    auto* c = app.add_subcommand("auto", "the automatic skeleton: grid at maxscale, refinement of heterogeneous "
                                         "elements to minscale, snap refine, rationalize, smooth");
    image.add_to(*c, true);
    c->add_option("--maxscale", maxscale, "largest element size in --units (default 60 S / 484, S = sqrt(W H) the mean side of the image)");
    c->add_option("--minscale", minscale, "size at which refinement stops (default 20 S / 484)");
    c->add_option("--threshold", threshold, "homogeneity below which an element is refined, in (0, 1] (default 0.9)");
    c->add_option("--units", units, "units of the scales: pixel (default), physical or fractional");
    c->add_option("--seed", seed, "random seed of rationalize and smooth (default 0)");
    c->add_option("--progress", progress, "a line per step on stderr: auto (when stderr is a terminal), yes or no");
    c->add_option("--step-pictures", step_pictures,
                  "also write a PNG of the skeleton after each step into this existing folder "
                  "(01-grid.png, 02-refine.png, ...)");
    c->add_option("--periodic", periodic, periodic_help);
    outputs.add_to(*c);
    picture.add_to(*c);
    c->callback([this] { run(); });
  }

  void run() {
    const phasemesh::Svg_options svg = picture.svg();
    outputs.check({image.path});
    if (!step_pictures.empty() && !std::filesystem::is_directory(step_pictures))
      throw phasemesh::Invalid_parameter("--step-pictures " + step_pictures + " is not an existing folder");
    const phasemesh::Units u = units_of(units);
    const phasemesh::Periodicity periodicity = periodicity_of(periodic);
    const bool show = shows_progress(progress);
    const phasemesh::Label_image labels = image.read();
    const phasemesh::Domain domain = phasemesh::domain_of(labels);
    const auto defaults = phasemesh::default_auto_scales(domain, u);
    const double max_scale = maxscale ? *maxscale : defaults.first;
    const double min_scale = minscale ? *minscale : std::min(max_scale, defaults.second);
    const phasemesh::Category_runs runs(labels);
    namespace np = phasemesh::parameters;
    const auto parameters =
        np::maxscale(max_scale).minscale(min_scale).threshold(threshold).units(u).random_seed(seed).periodicity(periodicity);
    Mesh mesh;
    Progress_visitor visitor;
    visitor.show = show;
    visitor.pictures = !step_pictures.empty();
    visitor.image = &labels;
    visitor.runs = &runs;
    visitor.svg = svg;
    // seconds: the steps alone (the progress lines' measurements excluded)
    const double seconds = visitor.show || visitor.pictures
                               ? phasemesh::auto_skeleton(mesh, runs, parameters.visitor(std::ref(visitor))).seconds
                               : phasemesh::auto_skeleton(mesh, runs, parameters).seconds;
    const auto measures = measure(mesh, runs);
    std::vector<std::pair<std::string, std::string>> pictures;
    for (const auto& [name, bytes] : visitor.pngs) {
      pictures.emplace_back((std::filesystem::path(step_pictures) / name).string(), bytes);
      check_not_input(pictures.back().first, {image.path});
    }
    outputs.write([&](const std::string& extension, std::ostream& out) {
      write_mesh(extension, out, mesh, labels, svg);
    }, pictures);
    std::cout << summary(mesh, measures, domain, seconds).dump() << std::endl;
  }
};

/// Prints one line per stage of mesh_image on stderr.
struct Mesh_progress_visitor : phasemesh::Mesh_image_visitor {
  void stage(const phasemesh::Mesh_image_stage& s, const Mesh&) {
    std::fprintf(stderr, "phasemesh: %-12s %8zu nodes %8zu elements  homogeneity index %.4f  %.3f s%s\n",
                 s.name.c_str(), s.nodes, s.elements, s.homogeneity_index, s.seconds,
                 s.run > 1 ? "  (second run, larger budget)" : "");
  }
};

struct Mesh_command {
  Image_options image;
  Outputs outputs{{"json", "vtu", "svg", "png", "msh", "inp"}};
  Picture_options picture;
  double homogeneity = 0.99;
  double min_angle = 20;
  std::optional<double> max_size;
  bool no_quads = false;
  std::string units = "pixel";
  unsigned int seed = 0;
  std::string progress = "auto", periodic;

  void add_to(CLI::App& app) {
    auto* c = app.add_subcommand("mesh", "the finite-element mesh with the fewest elements at a homogeneity target, "
                                         "no triangle angle below a floor (phasemesh's own method)");
    image.add_to(*c, true);
    c->add_option("--homogeneity", homogeneity, "the homogeneity index to reach at least, in (0, 1] (default 0.99)");
    c->add_option("--min-angle", min_angle, "the smallest triangle angle in degrees, in (0, 20.5] (default 20)");
    c->add_option("--max-size", max_size, "the longest element edge in --units (default: no bound)");
    c->add_flag("--no-quads", no_quads, "triangles only (default: quads where they fit, angles within [30, 150])");
    c->add_option("--units", units, "units of --max-size: pixel (default), physical or fractional");
    c->add_option("--seed", seed, "random seed of the smoothing order (default 0)");
    c->add_option("--periodic", periodic, periodic_help);
    c->add_option("--progress", progress, "a line per stage on stderr: auto (when stderr is a terminal), yes or no");
    outputs.add_to(*c);
    picture.add_to(*c);
    c->callback([this] { run(); });
  }

  void run() {
    const phasemesh::Svg_options svg = picture.svg();
    outputs.check({image.path});
    const phasemesh::Units u = units_of(units);
    const bool show = shows_progress(progress);
    const phasemesh::Periodicity periodicity = periodicity_of(periodic);
    const phasemesh::Label_image labels = image.read();
    const phasemesh::Category_runs runs(labels);
    namespace np = phasemesh::parameters;
    const auto parameters = np::homogeneity(homogeneity)
                                .min_angle(min_angle)
                                .max_size(max_size ? *max_size : std::numeric_limits<double>::infinity())
                                .quads(!no_quads)
                                .units(u)
                                .random_seed(seed)
                                .periodicity(periodicity);
    Mesh mesh;
    // seconds: the stages alone (the progress lines' measurements excluded)
    const double seconds = show ? phasemesh::mesh_image(mesh, runs, parameters.visitor(Mesh_progress_visitor())).seconds
                                : phasemesh::mesh_image(mesh, runs, parameters).seconds;
    const auto measures = measure(mesh, runs);
    outputs.write([&](const std::string& extension, std::ostream& out) {
      write_mesh(extension, out, mesh, labels, svg);
    });
    std::cout << summary(mesh, measures, phasemesh::domain_of(labels), seconds).dump() << std::endl;
  }
};

struct Stats_command {
  Image_options image;
  std::string skeleton;
  std::string csv;

  void add_to(CLI::App& app) {
    auto* c = app.add_subcommand("stats", "statistics of a skeleton over its image");
    image.add_to(*c, false, false);
    c->add_option("--skeleton", skeleton, "skeleton (.json); it gives the physical size")->required();
    c->add_option("--csv", csv,
                  "also write one row per element: element,area,illegal,homogeneity,"
                  "dominant_category,shape_energy");
    c->callback([this] { run(); });
  }

  void run() {
    if (!csv.empty()) {
      Outputs({"csv"}).check_path(csv);
      check_not_input(csv, {image.path, skeleton});
    }
    const Skeleton_input in = Skeleton_input::read(skeleton, image);
    const Mesh& mesh = in.mesh;
    const phasemesh::Label_image& labels = in.image;
    const auto start = std::chrono::steady_clock::now();
    const auto measures = phasemesh::measure_elements(mesh, phasemesh::Category_runs(labels));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!csv.empty()) {
      Output_transaction transaction;
      transaction.add(csv, [&](std::ostream& out) {
        out << std::setprecision(std::numeric_limits<double>::max_digits10);
        out << "element,area,illegal,homogeneity,dominant_category,shape_energy\n";
        for (std::size_t k = 0; k < measures.size(); ++k) {
          const auto& m = measures[k];
          out << k << ',' << m.area << ',' << (m.illegal ? 1 : 0) << ',' << m.homogeneity << ','
              << m.category << ',';
          if (!m.illegal) out << m.shape_energy;
          out << '\n';
        }
      });
      transaction.commit();
    }
    std::cout << summary(mesh, measures, in.domain, seconds).dump() << std::endl;
  }
};

/// The indices of the node group (nodes) or element group `name` of `mesh`
/// (--targets group:NAME; phasemesh/groups.h).
inline std::vector<std::size_t> group_indices(const Mesh& mesh, const std::string& name, bool nodes) {
  const std::vector<std::string> names = nodes ? phasemesh::node_group_names(mesh) : phasemesh::element_group_names(mesh);
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw phasemesh::Invalid_parameter(std::string("the skeleton has no ") + (nodes ? "node" : "element") + " group '" +
                                       name + "' (" + (known.empty() ? "it has none" : "it has " + known) + ")");
  }
  std::vector<std::size_t> ids;
  if (nodes)
    for (auto v : phasemesh::node_group(mesh, name)) ids.push_back(std::size_t(v));
  else
    for (auto f : phasemesh::element_group(mesh, name)) ids.push_back(std::size_t(f));
  return ids;
}

/// Reads whitespace-separated indices from a file (selections).
inline std::vector<std::size_t> read_indices(const std::string& path) {
  const std::vector<unsigned char> bytes = phasemesh::internal::read_file_bytes(path);
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  std::vector<std::size_t> indices;
  std::string word;
  while (in >> word) {
    if (word.find_first_not_of("0123456789") != std::string::npos || word.size() > 12)
      throw phasemesh::Invalid_parameter(path + ": '" + word + "' is not an index");
    indices.push_back(std::size_t(std::stoull(word)));
  }
  return indices;
}

/// refine and snap-refine.
struct Refine_command {
  Image_options image;
  Outputs outputs{{"json", "vtu", "svg", "png", "msh", "inp"}};
  Picture_options picture;
  std::string skeleton;
  std::string targets = "heterogeneous:0.9";
  std::string divider = "bisection";
  std::string rules = "quick";
  double minlength = 2.0;
  double alpha = 0.3;
  bool snap = false;

  void add_to(CLI::App& app, bool snap_refine) {
    snap = snap_refine;
    auto* c = snap ? app.add_subcommand("snap-refine", "refine where segments cross category boundaries "
                                                       "(refine with the transition-point divider)")
                   : app.add_subcommand("refine", "split elements along marked segments, as OOF2's Refine");
    image.add_to(*c, false, false);
    c->add_option("--skeleton", skeleton, "skeleton to refine (.json); it gives the physical size")->required();
    c->add_option("--targets", targets,
                  "heterogeneous:T (H < T, default 0.9), all, badly-shaped:T (aspect ratio > T), "
                  "heterogeneous-segments:T, selected:FILE (element indices) or group:NAME (an element group "
                  "of the skeleton)");
    if (!snap)
      c->add_option("--divider", divider, "bisection (default), trisection or transition-points");
    c->add_option("--minlength", minlength, "in pixels: shorter segments are not divided (default 2.0)");
    c->add_option("--rules", rules, "quick (default) or large");
    c->add_option("--alpha", alpha, "weight of homogeneity against shape in [0, 1] (default 0.3)");
    outputs.add_to(*c);
    picture.add_to(*c);
    c->callback([this] { run(); });
  }

  phasemesh::Refinement_targets parse_targets(const Mesh& mesh) const {
    const std::size_t colon = targets.find(':');
    const std::string kind = targets.substr(0, colon);
    const std::string argument = colon == std::string::npos ? "" : targets.substr(colon + 1);
    using T = phasemesh::Refinement_targets;
    if (kind == "all" && colon == std::string::npos) return T::all_elements();
    if (kind == "heterogeneous") return T::heterogeneous_elements(colon == std::string::npos ? 0.9 : threshold_of(argument, "--targets " + kind));
    if (kind == "badly-shaped") return T::badly_shaped_elements(colon == std::string::npos ? 5.0 : threshold_of(argument, "--targets " + kind));
    if (kind == "heterogeneous-segments")
      return T::heterogeneous_segments(colon == std::string::npos ? 0.9 : threshold_of(argument, "--targets " + kind));
    if (kind == "selected" && !argument.empty()) return T::selected_elements(read_indices(argument));
    if (kind == "group" && !argument.empty()) return T::selected_elements(group_indices(mesh, argument, false));
    throw phasemesh::Invalid_parameter("unknown --targets '" + targets +
                                       "': use heterogeneous:T, all, badly-shaped:T, "
                                       "heterogeneous-segments:T, selected:FILE or group:NAME");
  }

  void run() {
    const phasemesh::Svg_options svg = picture.svg();
    outputs.check({image.path, skeleton, selection_file(targets)});
    phasemesh::Refinement_divider d = phasemesh::Refinement_divider::transition_points;
    if (!snap) {
      if (divider == "bisection") d = phasemesh::Refinement_divider::bisection;
      else if (divider == "trisection") d = phasemesh::Refinement_divider::trisection;
      else if (divider != "transition-points")
        throw phasemesh::Invalid_parameter("unknown --divider '" + divider +
                                           "': use bisection, trisection or transition-points");
    }
    phasemesh::Refinement_rule_set r = phasemesh::Refinement_rule_set::quick;
    if (rules == "large") r = phasemesh::Refinement_rule_set::large;
    else if (rules != "quick") throw phasemesh::Invalid_parameter("unknown --rules '" + rules + "': use quick or large");
    Skeleton_input in = Skeleton_input::read(skeleton, image);
    const phasemesh::Refinement_targets target = parse_targets(in.mesh);
    const phasemesh::Category_runs runs(in.image);
    namespace np = phasemesh::parameters;
    const auto start = std::chrono::steady_clock::now();
    phasemesh::refine(in.mesh, runs,
                      np::refinement_targets(target).divider(d).minlength(minlength).rule_set(r).alpha(alpha));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto measures = measure(in.mesh, runs);
    outputs.write([&](const std::string& extension, std::ostream& out) {
      write_mesh(extension, out, in.mesh, in.image, svg);
    });
    std::cout << summary(in.mesh, measures, in.domain, seconds).dump() << std::endl;
  }
};

/// The --criterion option of the modifiers.
inline phasemesh::Acceptance_criterion parse_acceptance_criterion(const std::string& criterion, double alpha) {
  using C = phasemesh::Acceptance_criterion;
  if (criterion == "average-energy") return C::average_energy(alpha);
  if (criterion == "unconditional") return C::unconditional(alpha);
  if (criterion == "limited-average-energy") return C::limited_average_energy(alpha);
  if (criterion == "limited-unconditional") return C::limited_unconditional(alpha);
  throw phasemesh::Invalid_parameter("unknown --criterion '" + criterion +
                                     "': use average-energy, unconditional, limited-average-energy or "
                                     "limited-unconditional");
}

/// anneal, smooth, snap-nodes, snap-anneal, fix-illegal and relax.
struct Node_mover_command {
  enum class Which { anneal, smooth, snap_nodes, snap_anneal, fix_illegal, relax };
  Which which;
  Image_options image;
  Outputs outputs{{"json", "vtu", "svg", "png", "msh", "inp"}};
  Picture_options picture;
  std::string skeleton;
  std::string targets = "all";
  std::string criterion = "average-energy";
  double alpha = 0.3, temperature = 0.0, delta = 1.0, gamma = phasemesh::relax_default_gamma;
  std::size_t iterations = 5;
  unsigned int seed = 0;

  Node_mover_command(CLI::App& app, Which w) : which(w) {
    static const char* names[] = {"anneal", "smooth", "snap-nodes", "snap-anneal", "fix-illegal", "relax"};
    static const char* help[] = {"random node moves kept when the energy drops (OOF2's Anneal)",
                                 "move nodes to the average of their neighbours (OOF2's Smooth)",
                                 "move nodes onto transition points of their segments (OOF2's Snap Nodes)",
                                 "anneal with transition points as trial positions (OOF2 2.1's Snap Anneal)",
                                 "move nodes of illegal elements until none is left (OOF2's Fix Illegal Elements)",
                                 "move every node by a finite-element solve in which inhomogeneous and elongated "
                                 "elements contract (OOF2's Relax)"};
    auto* c = app.add_subcommand(names[int(w)], help[int(w)]);
    image.add_to(*c, false, false);
    c->add_option("--skeleton", skeleton, "skeleton (.json); it gives the physical size")->required();
    if (w == Which::relax) {
      iterations = 1;
      c->add_option("--gamma", gamma, "strength of the contraction (OOF2's node mobility; default 0.5)");
      c->add_option("--iterations", iterations, "number of solves (default 1)");
    } else if (w != Which::fix_illegal) {
      c->add_option("--targets", targets,
                    "all (default), non-boundary, heterogeneous:T, selected-nodes:FILE, "
                    "selected-elements:FILE (indices), group:NAME (a node group of the skeleton) or "
                    "element-group:NAME (the nodes of an element group)");
      c->add_option("--criterion", criterion,
                    "average-energy (default), unconditional, limited-average-energy or limited-unconditional");
    }
    if (w != Which::fix_illegal)
      c->add_option("--alpha", alpha, "weight of homogeneity against shape in [0, 1] (default 0.3)");
    if (w == Which::anneal || w == Which::smooth)
      c->add_option("--temperature", temperature, "T of the Metropolis rule exp(-dE/T) (default 0)");
    if (w == Which::anneal) c->add_option("--delta", delta, "width of the Gaussian moves in pixels (default 1; at most the image's larger side, or 1000)");
    if (w == Which::anneal || w == Which::smooth || w == Which::snap_anneal)
      c->add_option("--iterations", iterations, "number of iterations (default 5)");
    if (w != Which::relax) c->add_option("--seed", seed, "random seed; the same seed gives the same mesh (default 0)");
    outputs.add_to(*c);
    picture.add_to(*c);
    c->callback([this] { run(); });
  }

  phasemesh::Node_targets parse_targets(const Mesh& mesh) const {
    const std::size_t colon = targets.find(':');
    const std::string kind = targets.substr(0, colon), argument = colon == std::string::npos ? "" : targets.substr(colon + 1);
    using T = phasemesh::Node_targets;
    if (targets == "all") return T::all_nodes();
    if (targets == "non-boundary") return T::non_boundary_nodes();
    if (kind == "heterogeneous")
      return T::heterogeneous_elements(colon == std::string::npos ? 0.9 : threshold_of(argument, "--targets " + kind));
    if (kind == "selected-nodes" && !argument.empty()) return T::selected_nodes(read_indices(argument));
    if (kind == "selected-elements" && !argument.empty()) return T::selected_elements(read_indices(argument));
    if (kind == "group" && !argument.empty()) return T::selected_nodes(group_indices(mesh, argument, true));
    if (kind == "element-group" && !argument.empty()) return T::selected_elements(group_indices(mesh, argument, false));
    throw phasemesh::Invalid_parameter("unknown --targets '" + targets +
                                       "': use all, non-boundary, heterogeneous:T, selected-nodes:FILE, "
                                       "selected-elements:FILE, group:NAME or element-group:NAME");
  }


  void run() {
    const phasemesh::Svg_options svg = picture.svg();
    outputs.check({image.path, skeleton, selection_file(targets)});
    const phasemesh::Acceptance_criterion c = parse_acceptance_criterion(criterion, alpha);
    Skeleton_input in = Skeleton_input::read(skeleton, image);
    const phasemesh::Node_targets t = which == Which::relax ? phasemesh::Node_targets::all_nodes() : parse_targets(in.mesh);
    const phasemesh::Category_runs runs(in.image);
    namespace np = phasemesh::parameters;
    // each mover gets the names it reads (another name does not compile)
    const auto common = np::node_targets(t).acceptance_criterion(c).random_seed(seed);
    const auto iterated = common.iteration_control(phasemesh::Iteration_control::fixed(iterations));
    const auto start = std::chrono::steady_clock::now();
    switch (which) {
    case Which::anneal: phasemesh::anneal(in.mesh, runs, iterated.temperature(temperature).delta(delta)); break;
    case Which::smooth: phasemesh::smooth(in.mesh, runs, iterated.temperature(temperature)); break;
    case Which::snap_nodes: phasemesh::snap_nodes(in.mesh, runs, common); break;
    case Which::snap_anneal: phasemesh::snap_anneal(in.mesh, runs, iterated); break;
    case Which::fix_illegal: phasemesh::fix_illegal_elements(in.mesh, runs, np::random_seed(seed)); break;
    case Which::relax:
      phasemesh::relax(in.mesh, runs, np::alpha(alpha).gamma(gamma).number_of_iterations(iterations));
      break;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto measures = measure(in.mesh, runs);
    outputs.write([&](const std::string& extension, std::ostream& out) {
      write_mesh(extension, out, in.mesh, in.image, svg);
    });
    std::cout << summary(in.mesh, measures, in.domain, seconds).dump() << std::endl;
  }
};

/// split-quads, merge-triangles and swap-edges.
struct Topology_command {
  enum class Which { split_quads, merge_triangles, swap_edges, rationalize };
  Which which;
  Image_options image;
  Outputs outputs{{"json", "vtu", "svg", "png", "msh", "inp"}};
  Picture_options picture;
  std::string skeleton, targets = "all", criterion = "average-energy", method = "geographic";
  double alpha = 0.3;
  unsigned int seed = 0;
  phasemesh::Rationalizers rationalizers;
  std::string method_of_rationalize = "specified";

  Topology_command(CLI::App& app, Which w) : which(w) {
    static const char* names[] = {"split-quads", "merge-triangles", "swap-edges", "rationalize"};
    static const char* help[] = {"cut quads into two triangles (OOF2's Split Quads)",
                                 "join pairs of triangles of one phase into quads (OOF2's Merge Triangles)",
                                 "re-cut pairs of adjacent elements (OOF2's Swap Edges)",
                                 "remove short sides, split wide quads, remove bad triangles (OOF2's Rationalize)"};
    auto* c = app.add_subcommand(names[int(w)], help[int(w)]);
    image.add_to(*c, false, false);
    c->add_option("--skeleton", skeleton, "skeleton (.json); it gives the physical size")->required();
    c->add_option("--targets", targets,
                  "all (default), heterogeneous:T, badly-shaped:T, selected:FILE or group:NAME (an element group of "
                  "the skeleton)");
    c->add_option("--criterion", criterion,
                  "average-energy (default), unconditional, limited-average-energy or limited-unconditional");
    c->add_option("--alpha", alpha, "weight of homogeneity against shape in [0, 1] (default 0.3)");
    if (w == Which::split_quads) c->add_option("--method", method, "geographic (default) or trial-and-error");
    c->add_option("--seed", seed,
                  w == Which::split_quads ? "accepted for uniformity: split-quads visits the quads in order (default 0)"
                                          : "random seed; the same seed gives the same mesh (default 0)");
    if (w == Which::rationalize) {
      c->add_option("--ratio", rationalizers.ratio, "Remove Short Sides: side ratio (default 5)");
      c->add_option("--wide-angle", rationalizers.wide_angle_deg, "Split Wide Quads: angle in degrees (default 150)");
      c->add_option("--acute-angle", rationalizers.acute_angle_deg, "Remove Bad Triangles: acute angle (default 15)");
      c->add_option("--obtuse-angle", rationalizers.obtuse_angle_deg, "Remove Bad Triangles: obtuse angle (default 150)");
      c->add_option("--iterations", rationalizers.iterations, "number of iterations (default 1)");
      c->add_option("--method", method_of_rationalize,
                    "specified (default: every rationalizer with its thresholds) or automatic (no thresholds)");
    }
    outputs.add_to(*c);
    picture.add_to(*c);
    c->callback([this] { run(); });
  }

  phasemesh::Element_targets parse_targets(const Mesh& mesh) const {
    const std::size_t colon = targets.find(':');
    const std::string kind = targets.substr(0, colon), argument = colon == std::string::npos ? "" : targets.substr(colon + 1);
    using T = phasemesh::Element_targets;
    if (targets == "all") return T::all_elements();
    if (kind == "heterogeneous")
      return T::heterogeneous_elements(colon == std::string::npos ? 0.9 : threshold_of(argument, "--targets " + kind));
    if (kind == "badly-shaped")
      return T::badly_shaped_elements(colon == std::string::npos ? 0.4 : threshold_of(argument, "--targets " + kind));
    if (kind == "selected" && !argument.empty()) return T::selected_elements(read_indices(argument));
    if (kind == "group" && !argument.empty()) return T::selected_elements(group_indices(mesh, argument, false));
    throw phasemesh::Invalid_parameter("unknown --targets '" + targets +
                                       "': use all, heterogeneous:T, badly-shaped:T, selected:FILE or group:NAME");
  }

  void run() {
    const phasemesh::Svg_options svg = picture.svg();
    outputs.check({image.path, skeleton, selection_file(targets)});
    const phasemesh::Acceptance_criterion c = parse_acceptance_criterion(criterion, alpha);
    phasemesh::Split_method m = phasemesh::Split_method::geographic;
    if (method == "trial-and-error") m = phasemesh::Split_method::trial_and_error;
    else if (method != "geographic")
      throw phasemesh::Invalid_parameter("unknown --method '" + method + "': use geographic or trial-and-error");
    Skeleton_input in = Skeleton_input::read(skeleton, image);
    const phasemesh::Element_targets t = parse_targets(in.mesh);
    const phasemesh::Category_runs runs(in.image);
    namespace np = phasemesh::parameters;
    // (split-quads visits the quads in order: it takes no seed)
    const auto common = np::element_targets(t).acceptance_criterion(c);
    const auto parameters = common.random_seed(seed);
    const auto start = std::chrono::steady_clock::now();
    switch (which) {
    case Which::split_quads: phasemesh::split_quads(in.mesh, runs, common.split_method(m)); break;
    case Which::merge_triangles: phasemesh::merge_triangles(in.mesh, runs, parameters); break;
    case Which::swap_edges: phasemesh::swap_edges(in.mesh, runs, parameters); break;
    case Which::rationalize: {
      phasemesh::Rationalizers r = rationalizers;
      if (method_of_rationalize == "automatic") r.automatic = true;
      else if (method_of_rationalize != "specified")
        throw phasemesh::Invalid_parameter("unknown --method '" + method_of_rationalize +
                                           "': use specified or automatic");
      phasemesh::rationalize(in.mesh, runs, parameters.rationalizers(r));
      break;
    }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto measures = measure(in.mesh, runs);
    outputs.write([&](const std::string& extension, std::ostream& out) {
      write_mesh(extension, out, in.mesh, in.image, svg);
    });
    std::cout << summary(in.mesh, measures, in.domain, seconds).dump() << std::endl;
  }
};

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"phasemesh " PHASEMESH_VERSION_STRING
               ": finite-element meshes that follow the phases of a microstructure image"};
  app.require_subcommand(1);
  app.set_version_flag("--version", PHASEMESH_VERSION_STRING);
  Mesh_command mesh_command;
  mesh_command.add_to(app);
  Auto_command automatic;
  automatic.add_to(app);
  Grid_command grid;
  grid.add_to(app);
  Stats_command stats;
  stats.add_to(app);
  Refine_command refine, snap_refine;
  refine.add_to(app, false);
  snap_refine.add_to(app, true);
  using Which = Node_mover_command::Which;
  Node_mover_command anneal(app, Which::anneal), smooth(app, Which::smooth), snap_nodes(app, Which::snap_nodes),
      snap_anneal(app, Which::snap_anneal), fix_illegal(app, Which::fix_illegal), relax(app, Which::relax);
  using Topology = Topology_command::Which;
  Topology_command split_quads(app, Topology::split_quads), merge_triangles(app, Topology::merge_triangles),
      swap_edges(app, Topology::swap_edges), rationalize(app, Topology::rationalize);
  Grid3d_command grid3d;
  grid3d.add_to(app);
  Refine3d_command refine3d, snap_refine3d;
  refine3d.add_to(app, false);
  snap_refine3d.add_to(app, true);
  Move3d_command anneal3d, smooth3d, surface_smooth3d, snap_nodes3d;
  anneal3d.add_to(app, Move3d_command::Mover::anneal);
  smooth3d.add_to(app, Move3d_command::Mover::smooth);
  surface_smooth3d.add_to(app, Move3d_command::Mover::surface_smooth);
  snap_nodes3d.add_to(app, Move3d_command::Mover::snap_nodes);
  Rationalize3d_command rationalize3d;
  rationalize3d.add_to(app);
  Auto3d_command auto3d;
  auto3d.add_to(app);
  Mesh3d_command mesh3d;
  mesh3d.add_to(app);
  Stats3d_command stats3d;
  stats3d.add_to(app);
  signals::install();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(std::string(e.what()) + " (run with --help for the options)", 2);
  } catch (const phasemesh::Error& e) {
    return fail(e.what(), 1);
  } catch (const std::bad_alloc&) {
    return fail("out of memory while " + std::string(app.get_subcommands().empty() ? "starting" : "running " + app.get_subcommands()[0]->get_name()) +
                    ": the mesh or the image needs more memory than the machine gives; use a smaller image "
                    "(--max-pixels refuses large ones up front) or larger scales (--maxscale, --minscale, "
                    "--max-size, a lower --homogeneity)",
                1);
  } catch (const std::exception& e) {
    return fail(std::string("unexpected failure: ") + e.what(), 1);
  }
  return 0;
}
