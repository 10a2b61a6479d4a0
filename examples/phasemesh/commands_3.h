// examples/phasemesh/commands_3.h -- the tool's 3D subcommands: mesh3d,
// auto3d, grid3d, refine3d, snap-refine3d, the node movers, rationalize3d and stats3d
// (doc/method_3.md). The conventions of the 2D ones:
// -o may repeat (.json, .vtu, .msh, .inp), one JSON summary line on success,
// a one-line reason and status 1 (2 for bad options) on failure, all outputs
// written or none.
#ifndef PHASEMESH_TOOL_COMMANDS_3_H
#define PHASEMESH_TOOL_COMMANDS_3_H

#include "tool.h"

#include <phasemesh/anneal_3.h>
#include <phasemesh/auto_skeleton_3.h>
#include <phasemesh/category_volumes_3.h>
#include <phasemesh/energy_3.h>
#include <phasemesh/grid_skeleton_3.h>
#include <phasemesh/io/cut_planes_3.h>
#include <phasemesh/io/fe_mesh_3.h>
#include <phasemesh/io/read_volume_3.h>
#include <phasemesh/io/skeleton_3_json.h>
#include <phasemesh/mesh_volume_3.h>
#include <phasemesh/rationalize_3.h>
#include <phasemesh/refine_3.h>
#include <phasemesh/skeleton_statistics_3.h>
#include <phasemesh/smooth_3.h>
#include <phasemesh/snap_nodes_3.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace phasemesh_tool {

using Skeleton3 = phasemesh::Skeleton_3<Kernel>;

/// The volume options of the 3D subcommands.
struct Volume_options {
  std::vector<std::string> paths;
  bool labels = false;
  std::optional<double> threshold_grey;
  std::vector<double> size; // X Y Z, or empty
  std::size_t max_voxels = phasemesh::default_max_read_pixels;

  void add_to(CLI::App& app, bool positional) {
    const char* what = "label volume: a multi-page TIFF, a folder of slices, slice files in order, or a raw "
                       "volume's .json header";
    if (positional) app.add_option("VOLUME", paths, what)->required();
    else app.add_option("--volume", paths, what)->required();
    app.add_flag("--labels", labels, "the grey value of each voxel is its category");
    app.add_option("--threshold-grey", threshold_grey, "two phases: grey values >= G are category 1, the others 0");
    app.add_option("--size", size, "physical size X Y Z of the volume (default: 1 unit per voxel)")->expected(3);
    app.add_option("--max-voxels", max_voxels, "refuse a volume of more voxels than this (default 2^28)");
  }

  phasemesh::Label_volume_3 read() const {
    phasemesh::Image_read_options options;
    options.labels = labels;
    options.threshold_grey = threshold_grey;
    options.max_pixels = max_voxels;
    phasemesh::Label_volume_3 volume = phasemesh::read_label_volume_3(paths, options);
    if (!size.empty()) volume.set_physical_size(size[0], size[1], size[2]);
    return volume;
  }
};

/// Writes `s` in the format of `extension`; .png is the three cut planes
/// through `volume` (io/cut_planes_3.h).
inline void write_skeleton_3(const std::string& extension, std::ostream& out, const Skeleton3& s,
                             const phasemesh::Skeleton_3_file_info* info, const phasemesh::Label_volume_3& volume) {
  if (extension == "json") phasemesh::write_skeleton_3_json(out, s, info);
  else if (extension == "vtu") phasemesh::write_vtu_3(out, s);
  else if (extension == "msh") phasemesh::write_gmsh_3(out, s);
  else if (extension == "inp") phasemesh::write_abaqus_3(out, s);
  else if (extension == "png") phasemesh::write_cut_planes_png(out, s, volume);
}

/// The summary line of a 3D skeleton (elements' homogeneity written):
/// skeleton_statistics_3's counts, volume-weighted homogeneity index over the
/// legal tetrahedra, OOF3D's shape energy and dihedral angles.
inline nlohmann::ordered_json summary_3(const Skeleton3& s, double seconds) {
  const phasemesh::Skeleton_statistics_3 t = phasemesh::skeleton_statistics_3(s);
  nlohmann::ordered_json j;
  j["nodes"] = t.nodes;
  j["tetrahedra"] = t.elements;
  j["illegal"] = t.illegal;
  j["homogeneity_index"] = t.homogeneity_index;
  j["mean_shape_energy"] = t.mean_shape_energy;
  j["max_shape_energy"] = t.elements ? t.max_shape_energy : -std::numeric_limits<double>::infinity();
  j["min_dihedral_deg"] = t.min_dihedral_deg;
  j["max_dihedral_deg"] = t.max_dihedral_deg;
  j["seconds"] = seconds;
  return j;
}

/// A 3D skeleton file and the volume it was made on (which must have its
/// voxel counts; it takes the skeleton's physical size).
struct Skeleton_3_input {
  Skeleton3 skeleton;
  phasemesh::Skeleton_3_file_info info;
  std::optional<phasemesh::Label_volume_3> volume;

  /// read(), after checking that no output overwrites an input.
  static Skeleton_3_input read_for(const std::string& path, const Volume_options& options, const Outputs& outputs) {
    std::vector<std::string> inputs = options.paths;
    inputs.push_back(path);
    outputs.check(inputs);
    return read(path, options);
  }

  static Skeleton_3_input read(const std::string& path, const Volume_options& options) {
    Skeleton_3_input in;
    in.skeleton = phasemesh::read_skeleton_3_json<Kernel>(path, &in.info);
    in.volume = options.read();
    const auto& v = *in.volume;
    const auto& n = in.info.isize;
    if (n[0] != 0 && (n[0] != v.width() || n[1] != v.height() || n[2] != v.depth()))
      throw phasemesh::Invalid_parameter("the skeleton was made on a " + std::to_string(n[0]) + " x " +
                                         std::to_string(n[1]) + " x " + std::to_string(n[2]) + " voxel volume, but " +
                                         options.paths[0] + " has " + std::to_string(v.width()) + " x " +
                                         std::to_string(v.height()) + " x " + std::to_string(v.depth()) + " voxels");
    const auto& size = in.skeleton.size();
    in.volume->set_physical_size(size[0], size[1], size[2]);
    return in;
  }
};

inline nlohmann::json microstructure_of(const phasemesh::Label_volume_3& v) {
  nlohmann::json ms;
  ms["size"] = {v.physical_width(), v.physical_height(), v.physical_depth()};
  ms["isize"] = {v.width(), v.height(), v.depth()};
  if (!v.category_names().empty()) {
    nlohmann::json groups;
    for (std::size_t c = 0; c < v.category_names().size(); ++c) groups[std::to_string(c)] = {v.category_names()[c]};
    ms["groups_of_category"] = groups;
  }
  return ms;
}

struct Grid3d_command {
  Volume_options volume;
  Outputs outputs{{"json", "vtu", "msh", "inp", "png"}};
  std::size_t nx = 0, ny = 0, nz = 0;
  std::string arrangement = "moderate";

  void add_to(CLI::App& app) {
    auto* c = app.add_subcommand("grid3d", "a regular grid of cubes cut into five tetrahedra (OOF3D's TetraSkeleton)");
    volume.add_to(*c, true);
    c->add_option("--nx", nx, "number of cubes along x")->required();
    c->add_option("--ny", ny, "number of cubes along y")->required();
    c->add_option("--nz", nz, "number of cubes along z")->required();
    c->add_option("--arrangement", arrangement, "moderate (default) or middling");
    outputs.add_to(*c);
    c->callback([this] { run(); });
  }

  void run() {
    if (arrangement != "moderate" && arrangement != "middling")
      throw phasemesh::Invalid_parameter("unknown --arrangement '" + arrangement + "': use moderate or middling");
    outputs.check(volume.paths);
    const phasemesh::Label_volume_3 v = volume.read();
    const auto start = std::chrono::steady_clock::now();
    Skeleton3 s;
    phasemesh::make_grid_skeleton_3(s, v, nx, ny, nz,
                                    phasemesh::parameters::arrangement(arrangement == "middling"
                                                                           ? phasemesh::Arrangement::middling
                                                                           : phasemesh::Arrangement::moderate));
    phasemesh::update_homogeneity_3(s, phasemesh::Voxel_runs_3(v));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    phasemesh::Skeleton_3_file_info info;
    info.microstructure = microstructure_of(v);
    outputs.write([&](const std::string& e, std::ostream& out) { write_skeleton_3(e, out, s, &info, v); });
    std::cout << summary_3(s, seconds).dump() << std::endl;
  }
};

/// The Length_unit_3 named by --units.
inline phasemesh::Length_unit_3 length_unit_of(const std::string& units) {
  if (units == "voxel") return phasemesh::Length_unit_3::voxel;
  if (units == "physical") return phasemesh::Length_unit_3::physical;
  if (units == "fractional") return phasemesh::Length_unit_3::fractional;
  throw phasemesh::Invalid_parameter("unknown --units '" + units + "': use voxel, physical or fractional");
}

/// --criterion unconditional | min-volume:T:UNIT | min-length:T:UNIT | min-area:T:UNIT
inline phasemesh::Refinement_criterion_3 criterion_of(const std::string& text) {
  using C = phasemesh::Refinement_criterion_3;
  if (text == "unconditional") return C::unconditionally();
  const std::size_t a = text.find(':'), b = a == std::string::npos ? a : text.find(':', a + 1);
  if (b == std::string::npos)
    throw phasemesh::Invalid_parameter("unknown --criterion '" + text +
                                       "': use unconditional, min-volume:T:UNIT, min-length:T:UNIT or min-area:T:UNIT "
                                       "(UNIT voxel, physical or fractional)");
  const std::string kind = text.substr(0, a), unit = text.substr(b + 1);
  const double threshold = threshold_of(text.substr(a + 1, b - a - 1), "--criterion " + kind);
  phasemesh::Length_unit_3 u;
  if (unit == "voxel") u = phasemesh::Length_unit_3::voxel;
  else if (unit == "physical") u = phasemesh::Length_unit_3::physical;
  else if (unit == "fractional") u = phasemesh::Length_unit_3::fractional;
  else throw phasemesh::Invalid_parameter("--criterion: unknown unit '" + unit + "': use voxel, physical or fractional");
  if (kind == "min-volume") return C::minimum_volume(threshold, u);
  if (kind == "min-length") return C::minimum_length(threshold, u);
  if (kind == "min-area") return C::minimum_area(threshold, u);
  throw phasemesh::Invalid_parameter("unknown --criterion kind '" + kind + "': use min-volume, min-length or min-area");
}

/// --targets all | heterogeneous:T | heterogeneous-edges:T[:selected-segments|:selected-elements] |
/// selected-edges | selected-faces | selected-elements | element-group:NAME | segment-group:NAME | face-group:NAME
inline phasemesh::Refinement_targets_3 targets_of(const std::string& text) {
  using T = phasemesh::Refinement_targets_3;
  auto after = [&](const char* prefix) { return text.substr(std::string(prefix).size()); };
  auto starts = [&](const char* prefix) { return text.rfind(prefix, 0) == 0; };
  if (text == "all") return T::all_elements();
  if (text == "selected-edges") return T::selected_segments();
  if (text == "selected-faces") return T::selected_faces();
  if (text == "selected-elements") return T::selected_elements();
  if (starts("element-group:")) return T::element_group(after("element-group:"));
  if (starts("segment-group:")) return T::segment_group(after("segment-group:"));
  if (starts("face-group:")) return T::face_group(after("face-group:"));
  if (starts("heterogeneous-edges:")) {
    // heterogeneous-edges:T[:selected-segments|:selected-elements]
    std::string rest = after("heterogeneous-edges:");
    T::Segments from = T::Segments::all;
    const std::size_t colon = rest.find(':');
    if (colon != std::string::npos) {
      const std::string where = rest.substr(colon + 1);
      rest = rest.substr(0, colon);
      if (where == "selected-segments") from = T::Segments::selected_segments;
      else if (where == "selected-elements") from = T::Segments::selected_elements;
      else
        throw phasemesh::Invalid_parameter("--targets '" + text +
                                           "': choose the segments from selected-segments or selected-elements");
    }
    return T::heterogeneous_segments(threshold_of(rest, "--targets heterogeneous-edges"), from);
  }
  if (starts("heterogeneous:"))
    return T::heterogeneous_elements(threshold_of(after("heterogeneous:"), "--targets heterogeneous"));
  throw phasemesh::Invalid_parameter("unknown --targets '" + text +
                                     "': use all, heterogeneous:T, heterogeneous-edges:T[:selected-segments|:selected-elements], "
                                     "selected-edges, selected-faces, selected-elements, element-group:NAME, segment-group:NAME "
                                     "or face-group:NAME");
}

struct Refine3d_command {
  Volume_options volume;
  Outputs outputs{{"json", "vtu", "msh", "inp", "png"}};
  std::string skeleton, targets = "heterogeneous:0.9", criterion = "unconditional";
  double alpha = 0.3, min_distance = 1.0;
  unsigned int seed = 17;
  bool snap = false;

  void add_to(CLI::App& app, bool snap_refine) {
    snap = snap_refine;
    auto* c = snap ? app.add_subcommand("snap-refine3d", "divide the marked segments of a 3D skeleton at their "
                                                         "transition points, as OOF3D's Snap Refine")
                   : app.add_subcommand("refine3d", "bisect the marked segments of a 3D skeleton, as OOF3D's Refine");
    if (snap)
      c->add_option("--min-distance", min_distance,
                    "divide a segment only where its transition point is farther than this many of the largest "
                    "voxel edges from both ends (default 1)");
    volume.add_to(*c, false);
    c->add_option("--skeleton", skeleton, "the 3D skeleton (.json)")->required();
    c->add_option("--targets", targets,
                  "all, heterogeneous:T (default 0.9), heterogeneous-edges:T[:selected-segments|:selected-elements], "
                  "selected-edges, selected-faces, selected-elements, "
                  "element-group:NAME, segment-group:NAME, face-group:NAME (selections and groups from the skeleton file)");
    c->add_option("--criterion", criterion, "unconditional (default), min-volume:T:UNIT, min-length:T:UNIT, "
                                            "min-area:T:UNIT; UNIT voxel, physical or fractional");
    c->add_option("--alpha", alpha, "weight of homogeneity against shape in choosing a rule (default 0.3)");
    c->add_option("--seed", seed, "seed of the visiting order (default 17, OOF3D's)");
    outputs.add_to(*c);
    c->callback([this] { run(); });
  }

  void run() {
    const auto t = targets_of(targets);
    const auto k = criterion_of(criterion);
    Skeleton_3_input in = Skeleton_3_input::read_for(skeleton, volume, outputs);
    const auto start = std::chrono::steady_clock::now();
    const phasemesh::Voxel_runs_3 runs(*in.volume);
    namespace np = phasemesh::parameters;
    const auto parameters = np::refinement_targets(t).refinement_criterion(k).alpha(alpha).random_seed(seed);
    if (snap) phasemesh::snap_refine_3(in.skeleton, runs, parameters.min_distance(min_distance));
    else phasemesh::refine_3(in.skeleton, runs, parameters);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    outputs.write(
        [&](const std::string& e, std::ostream& out) { write_skeleton_3(e, out, in.skeleton, &in.info, *in.volume); });
    std::cout << summary_3(in.skeleton, seconds).dump() << std::endl;
  }
};

/// --targets all | selected-nodes | node-group:NAME | selected-elements | heterogeneous:T | element-group:NAME
inline phasemesh::Node_targets_3 node_targets_of(const std::string& text) {
  using T = phasemesh::Node_targets_3;
  auto after = [&](const char* prefix) { return text.substr(std::string(prefix).size()); };
  auto starts = [&](const char* prefix) { return text.rfind(prefix, 0) == 0; };
  if (text == "all") return T::all_nodes();
  if (text == "selected-nodes") return T::selected_nodes();
  if (text == "selected-elements") return T::selected_elements();
  if (starts("node-group:")) return T::node_group(after("node-group:"));
  if (starts("element-group:")) return T::element_group(after("element-group:"));
  if (starts("heterogeneous:"))
    return T::heterogeneous_elements(threshold_of(after("heterogeneous:"), "--targets heterogeneous"));
  throw phasemesh::Invalid_parameter("unknown --targets '" + text +
                                     "': use all, selected-nodes, node-group:NAME, selected-elements, heterogeneous:T "
                                     "or element-group:NAME");
}

/// anneal3d, smooth3d, surface-smooth3d and snap-nodes3d: OOF3D's node movers.
struct Move3d_command {
  enum class Mover { anneal, smooth, surface_smooth, snap_nodes };
  Volume_options volume;
  Outputs outputs{{"json", "vtu", "msh", "inp", "png"}};
  std::string skeleton, targets = "all";
  double alpha = 0.3, temperature = 0, delta = 1.0, gamma = 0.1;
  std::size_t iterations = 5;
  unsigned int seed = 17;
  bool float_positions = false;
  Mover mover = Mover::anneal;

  void add_to(CLI::App& app, Mover m) {
    mover = m;
    CLI::App* c = nullptr;
    if (mover == Mover::anneal) {
      c = app.add_subcommand("anneal3d", "move the nodes of a 3D skeleton by random steps kept when the energy drops, "
                                         "as OOF3D's Anneal");
      c->add_option("--delta", delta, "the Gaussian step's width, in voxels along each axis (default 1)");
    } else if (mover == Mover::smooth) {
      c = app.add_subcommand("smooth3d", "move each node of a 3D skeleton to the mean of its neighbours when the "
                                         "energy does not rise, as OOF3D's Smooth");
    } else if (mover == Mover::surface_smooth) {
      c = app.add_subcommand("surface-smooth3d", "move the nodes on the phase boundaries of a 3D skeleton towards "
                                                 "their neighbours on them, as OOF3D's Surface Smooth");
      c->add_option("--gamma", gamma, "how far towards the neighbours' mean, in (0, 1] (default 0.1)");
    } else {
      c = app.add_subcommand("snap-nodes3d", "move nodes of a 3D skeleton onto the transition points of their "
                                             "elements' edges, as OOF3D's Snap Nodes");
    }
    volume.add_to(*c, false);
    c->add_option("--skeleton", skeleton, "the 3D skeleton (.json)")->required();
    if (mover == Mover::snap_nodes)
      c->add_option("--targets", targets,
                    "the elements to snap: all (default), selected-elements or heterogeneous:T (H < T)");
    else if (mover != Mover::surface_smooth)
      c->add_option("--targets", targets,
                    "all (default), selected-nodes, node-group:NAME, selected-elements, heterogeneous:T, "
                    "element-group:NAME (the nodes of those elements; selections and groups from the skeleton file)");
    c->add_option("--alpha", alpha, "weight of homogeneity against shape in the energy (default 0.3)");
    if (mover != Mover::snap_nodes) {
      c->add_option("--temperature", temperature, "keep a move that raises the energy by dE with probability "
                                                  "exp(-dE/T) (default 0)");
      c->add_option("--iterations", iterations, "number of iterations (default 5)");
    }
    c->add_option("--seed", seed, "seed of OOF3D's generator (default 17, OOF3D's)");
    c->add_flag("--float-positions", float_positions,
                "round every moved node to single precision, as OOF3D stores positions (with seed 17 this repeats "
                "OOF3D's runs node for node)");
    outputs.add_to(*c);
    c->callback([this] { run(); });
  }

  void run() {
    const auto t = node_targets_of(targets);
    Skeleton_3_input in = Skeleton_3_input::read_for(skeleton, volume, outputs);
    const auto start = std::chrono::steady_clock::now();
    const phasemesh::Voxel_runs_3 runs(*in.volume);
    namespace np = phasemesh::parameters;
    const auto common = np::alpha(alpha)
                            .temperature(temperature)
                            .iteration_control(phasemesh::Iteration_control::fixed(iterations))
                            .random_seed(seed)
                            .float_positions(float_positions);
    if (mover == Mover::anneal) phasemesh::anneal_3(in.skeleton, runs, common.node_targets(t).delta(delta));
    else if (mover == Mover::smooth) phasemesh::smooth_3(in.skeleton, runs, common.node_targets(t));
    else if (mover == Mover::surface_smooth) phasemesh::surface_smooth_3(in.skeleton, runs, common.gamma(gamma));
    else
      phasemesh::snap_nodes_3(in.skeleton, runs,
                              np::node_targets(t).alpha(alpha).random_seed(seed).float_positions(float_positions));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    outputs.write(
        [&](const std::string& e, std::ostream& out) { write_skeleton_3(e, out, in.skeleton, &in.info, *in.volume); });
    std::cout << summary_3(in.skeleton, seconds).dump() << std::endl;
  }
};

/// rationalize3d: OOF3D's Rationalize (RemoveBadTetrahedra).
struct Rationalize3d_command {
  Volume_options volume;
  Outputs outputs{{"json", "vtu", "msh", "inp", "png"}};
  std::string skeleton;
  double alpha = 0.3, acute = 15, obtuse = 150;
  bool automatic = false, float_positions = false;
  unsigned int seed = 17;

  void add_to(CLI::App& app) {
    auto* c = app.add_subcommand("rationalize3d", "remove badly shaped tetrahedra of a 3D skeleton by merging, "
                                                  "flipping and moving nodes, as OOF3D's Rationalize");
    volume.add_to(*c, false);
    c->add_option("--skeleton", skeleton, "the 3D skeleton (.json)")->required();
    c->add_option("--alpha", alpha, "weight of homogeneity against shape in the energy (default 0.3)");
    c->add_option("--acute", acute, "a face corner or dihedral angle at most this is bad, degrees (default 15)");
    c->add_option("--obtuse", obtuse, "a face corner or dihedral angle at least this is bad, degrees (default 150)");
    c->add_flag("--automatic", automatic, "propose every fix for every tetrahedron, whatever its angles");
    c->add_option("--seed", seed, "seed of OOF3D's generator (default 17, OOF3D's)");
    c->add_flag("--float-positions", float_positions, "round every new position to single precision, as OOF3D");
    outputs.add_to(*c);
    c->callback([this] { run(); });
  }

  void run() {
    phasemesh::Rationalizers_3 r;
    r.acute_angle_deg = acute;
    r.obtuse_angle_deg = obtuse;
    r.automatic = automatic;
    r.check();
    Skeleton_3_input in = Skeleton_3_input::read_for(skeleton, volume, outputs);
    const auto start = std::chrono::steady_clock::now();
    namespace np = phasemesh::parameters;
    phasemesh::rationalize_3(in.skeleton, phasemesh::Voxel_runs_3(*in.volume),
                             np::alpha(alpha).rationalizers(r).random_seed(seed).float_positions(float_positions));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    outputs.write(
        [&](const std::string& e, std::ostream& out) { write_skeleton_3(e, out, in.skeleton, &in.info, *in.volume); });
    std::cout << summary_3(in.skeleton, seconds).dump() << std::endl;
  }
};

/// Prints one line per step of auto_skeleton_3 on stderr.
struct Progress_3_visitor : phasemesh::Auto_skeleton_visitor {
  void step(const phasemesh::Auto_step& s, const Skeleton3&) {
    std::fprintf(stderr, "phasemesh: %-12s %8zu tetrahedra  homogeneity index %.4f  %.3f s\n", s.name.c_str(),
                 s.elements, s.homogeneity_index, s.seconds);
  }
};

/// auto3d: the automatic 3D skeleton (phasemesh/auto_skeleton_3.h).
struct Auto3d_command {
  Volume_options volume;
  Outputs outputs{{"json", "vtu", "msh", "inp", "png"}};
  std::optional<double> maxscale, minscale;
  double threshold = 0.9;
  std::string units = "voxel", progress = "auto", arrangement = "moderate";
  unsigned int seed = 17;
  phasemesh::Auto_steps_3 steps;
  std::size_t smooth_iterations = 5;

  void add_to(CLI::App& app) {
    auto* c = app.add_subcommand("auto3d", "the automatic 3D skeleton: grid at maxscale, refinement of heterogeneous "
                                           "tetrahedra to minscale, snap refine, rationalize, smooth");
    volume.add_to(*c, true);
    c->add_option("--maxscale", maxscale, "largest element size in --units (default 60 S / 484, at least 4 voxels; "
                                          "S the geometric mean of the box's sides)");
    c->add_option("--minscale", minscale, "size at which refinement stops (default 20 S / 484, at least 1 voxel)");
    c->add_option("--threshold", threshold, "homogeneity below which a tetrahedron is refined, in (0, 1] (default 0.9)");
    c->add_option("--units", units, "units of the scales: voxel (default), physical or fractional");
    c->add_option("--seed", seed, "seed of every randomised step (default 17, OOF3D's)");
    c->add_option("--arrangement", arrangement, "the grid's cube cutting: moderate (default) or middling");
    c->add_option("--refine-alpha", steps.refine_alpha, "alpha of Refine's choice of rule (default 0.8)");
    c->add_option("--snap-min-distance", steps.snap_min_distance,
                  "Snap Refine divides a segment only this many largest voxel edges from its ends (default 1)");
    c->add_option("--rationalize-iterations", steps.rationalize_iterations,
                  "passes of Rationalize, 0 for none (default 2)");
    c->add_option("--smooth-iterations", smooth_iterations, "iterations of Smooth, 0 for none (default 5)");
    c->add_option("--progress", progress, "a line per step on stderr: auto (when stderr is a terminal), yes or no");
    outputs.add_to(*c);
    c->callback([this] { run(); });
  }

  void run() {
    const phasemesh::Length_unit_3 u = length_unit_of(units);
    if (arrangement != "moderate" && arrangement != "middling")
      throw phasemesh::Invalid_parameter("unknown --arrangement '" + arrangement + "': use moderate or middling");
    steps.arrangement = arrangement == "middling" ? phasemesh::Arrangement::middling : phasemesh::Arrangement::moderate;
    steps.smooth = smooth_iterations > 0;
    if (steps.smooth) steps.smooth_iterations = phasemesh::Iteration_control::fixed(smooth_iterations);
    steps.check();
    const bool show = shows_progress(progress);
    outputs.check(volume.paths);
    const phasemesh::Label_volume_3 v = volume.read();
    const phasemesh::Voxel_runs_3 runs(v);
    const auto defaults = phasemesh::default_auto_scales_3(runs, u);
    const double max_scale = maxscale ? *maxscale : defaults.first;
    const double min_scale = minscale ? *minscale : std::min(max_scale, defaults.second);
    namespace np = phasemesh::parameters;
    const auto parameters =
        np::maxscale(max_scale).minscale(min_scale).threshold(threshold).units(u).random_seed(seed).auto_steps(steps);
    Skeleton3 s;
    Progress_3_visitor visitor;
    // seconds: the steps alone (the progress lines' measurements excluded)
    const double seconds = show ? phasemesh::auto_skeleton_3(s, runs, parameters.visitor(std::ref(visitor))).seconds
                                : phasemesh::auto_skeleton_3(s, runs, parameters).seconds;
    phasemesh::Skeleton_3_file_info info;
    info.microstructure = microstructure_of(v);
    outputs.write([&](const std::string& e, std::ostream& out) { write_skeleton_3(e, out, s, &info, v); });
    std::cout << summary_3(s, seconds).dump() << std::endl;
  }
};

/// Prints a line per grid mesh_volume_3 tries, and its progress, on stderr.
struct Mesh3d_progress_visitor : phasemesh::Modifier_visitor {
  std::size_t grid = 0;
  void started(const char*) { std::fprintf(stderr, "phasemesh: mesh3d grid %zu\n", ++grid); }
  void progress(const char*, std::size_t tetrahedra, std::size_t) {
    std::fprintf(stderr, "phasemesh: mesh3d grid %zu  %zu tetrahedra\n", grid, tetrahedra);
  }
};

/// mesh3d: the volume mesh (phasemesh/mesh_volume_3.h).
struct Mesh3d_command {
  Volume_options volume;
  Outputs outputs{{"json", "vtu", "msh", "inp", "png"}};
  double homogeneity = 0.98, min_dihedral = 10;
  std::optional<double> max_size;
  std::string units = "voxel", progress = "auto";
  bool no_moves = false;

  void add_to(CLI::App& app) {
    auto* c = app.add_subcommand("mesh3d", "a tetrahedral mesh of the volume at a homogeneity target with few "
                                           "tetrahedra and no dihedral angle below a floor (Kuhn cubes refined by "
                                           "bisection)");
    volume.add_to(*c, true);
    c->add_option("--homogeneity", homogeneity, "the volume-weighted homogeneity index to reach, in (0, 1] (default 0.98)");
    c->add_option("--min-dihedral", min_dihedral, "the smallest dihedral angle allowed, degrees in [0, 45] (default 10)");
    c->add_option("--max-size", max_size, "the longest tetrahedron edge, in --units (default: no bound)");
    c->add_option("--units", units, "units of --max-size: voxel (default), physical or fractional");
    c->add_flag("--no-moves", no_moves,
                "bisection alone, no node moves: dihedral angles 45-120 degrees on cubic voxels, more tetrahedra");
    c->add_option("--progress", progress, "progress lines on stderr: auto (when stderr is a terminal), yes or no");
    outputs.add_to(*c);
    c->callback([this] { run(); });
  }

  void run() {
    const phasemesh::Length_unit_3 u = length_unit_of(units);
    const bool show = shows_progress(progress);
    outputs.check(volume.paths);
    const phasemesh::Label_volume_3 v = volume.read();
    namespace np = phasemesh::parameters;
    const auto parameters = np::homogeneity(homogeneity)
                                .min_dihedral(min_dihedral)
                                .max_size(max_size ? *max_size : std::numeric_limits<double>::infinity())
                                .units(u)
                                .move_nodes(!no_moves);
    Skeleton3 s;
    Mesh3d_progress_visitor visitor;
    const double seconds = show ? phasemesh::mesh_volume_3(s, v, parameters.visitor(std::ref(visitor))).seconds
                                : phasemesh::mesh_volume_3(s, v, parameters).seconds;
    phasemesh::Skeleton_3_file_info info;
    info.microstructure = microstructure_of(v);
    outputs.write([&](const std::string& e, std::ostream& out) { write_skeleton_3(e, out, s, &info, v); });
    std::cout << summary_3(s, seconds).dump() << std::endl;
  }
};

struct Stats3d_command {
  Volume_options volume;
  std::string skeleton, csv;

  void add_to(CLI::App& app) {
    auto* c = app.add_subcommand("stats3d", "statistics of a 3D skeleton over its volume");
    volume.add_to(*c, false);
    c->add_option("--skeleton", skeleton, "the 3D skeleton (.json)")->required();
    c->add_option("--csv", csv, "also write one line per tetrahedron to this file");
    c->callback([this] { run(); });
  }

  void run() {
    std::vector<std::string> inputs = volume.paths;
    inputs.push_back(skeleton);
    if (!csv.empty()) check_not_input(csv, inputs);
    Skeleton_3_input in = Skeleton_3_input::read(skeleton, volume);
    const auto start = std::chrono::steady_clock::now();
    phasemesh::update_homogeneity_3(in.skeleton, phasemesh::Voxel_runs_3(*in.volume));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!csv.empty()) {
      Output_transaction transaction;
      transaction.add(csv, [&](std::ostream& out) {
        out << "element,category,homogeneity,shape_energy,volume,min_dihedral_deg\n";
        out.precision(17);
        const auto& s = in.skeleton;
        for (std::uint32_t e = 0; e < s.number_of_elements(); ++e) {
          const auto& t = s.element(e);
          const auto &p0 = s.point(t[0]), &p1 = s.point(t[1]), &p2 = s.point(t[2]), &p3 = s.point(t[3]);
          const auto angles = phasemesh::dihedral_angles_3(p0, p1, p2, p3);
          out << e << ',' << s.category(e) << ',' << s.homogeneity(e) << ','
              << phasemesh::Oof3d_shape_energy_3()(p0, p1, p2, p3) << ','
              << CGAL::to_double(phasemesh::signed_volume_3(p0, p1, p2, p3)) << ','
              << *std::min_element(angles.begin(), angles.end()) << '\n';
        }
      });
      transaction.commit();
    }
    std::cout << summary_3(in.skeleton, seconds).dump() << std::endl;
  }
};

} // namespace phasemesh_tool

#endif // PHASEMESH_TOOL_COMMANDS_3_H
