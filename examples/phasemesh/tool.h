// examples/phasemesh/tool.h -- what every subcommand of the phasemesh tool
// shares: image options, the output transaction (-o may repeat, the
// extension picks the format, nothing is left behind on failure), and the
// one-line JSON summary.
#ifndef PHASEMESH_EXAMPLES_TOOL_H
#define PHASEMESH_EXAMPLES_TOOL_H

#include <phasemesh/domain.h>
#include <phasemesh/exceptions.h>
#include <phasemesh/internal/io/write_file.h>
#include <phasemesh/io/fe_mesh.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/io/png_picture.h>
#include <phasemesh/io/svg.h>
#include <phasemesh/io/vtu.h>
#include <phasemesh/label_image.h>
#include <phasemesh/category_runs.h>
#include <phasemesh/legality.h>
#include <phasemesh/skeleton.h>
#include <phasemesh/skeleton_statistics.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

namespace phasemesh_tool {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = phasemesh::Skeleton<Kernel>;

/// The image options every subcommand that reads an image takes.
struct Image_options {
  std::string path;
  bool labels = false;
  std::optional<double> threshold_grey;
  std::vector<double> size; // W H, or empty
  std::size_t max_pixels = phasemesh::default_max_read_pixels;

  void add_to(CLI::App& app, bool positional, bool with_size = true) {
    if (positional)
      app.add_option("IMAGE", path, "label image (PNG, PGM/PPM/PBM or TIFF)")->required();
    else
      app.add_option("--image", path, "label image (PNG, PGM/PPM/PBM or TIFF)")->required();
    app.add_flag("--labels", labels,
                 "the grey value of each pixel is its category (a label image 0..k-1)");
    app.add_option("--threshold-grey", threshold_grey,
                   "two phases: grey values >= G are category 1, the others 0");
    if (with_size)
      app.add_option("--size", size, "physical size W H of the image (default: 1 unit per pixel)")
          ->expected(2);
    app.add_option("--max-pixels", max_pixels,
                   "refuse an image of more pixels than this before decoding it (default 2^28 = 268435456)");
  }

  phasemesh::Label_image read() const {
    phasemesh::Image_read_options options;
    options.labels = labels;
    options.threshold_grey = threshold_grey;
    options.max_pixels = max_pixels;
    phasemesh::Label_image image = phasemesh::read_label_image(path, options);
    if (!size.empty()) image.set_physical_size(size[0], size[1]);
    return image;
  }
};

/// Whether --progress VALUE prints progress lines (auto: when stderr is a
/// terminal).
inline bool shows_progress(const std::string& progress) {
  if (progress != "auto" && progress != "yes" && progress != "no")
    throw phasemesh::Invalid_parameter("unknown --progress '" + progress + "': use auto, yes or no");
  return progress == "yes" || (progress == "auto" && isatty(2));
}

/// The finite number `text` is, for option `option` (e.g. "--targets
/// heterogeneous"); throws Invalid_parameter naming both otherwise.
inline double threshold_of(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value))
    throw phasemesh::Invalid_parameter(option + ": '" + text + "' is not a number");
  return value;
}

/// Whether two paths name the same file: the same device and inode when both
/// exist, the same path once links are followed otherwise.
inline bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  return phasemesh::internal::resolved_path(a) == phasemesh::internal::resolved_path(b);
}

namespace signals {

// The temporary files of the running transaction, for the handler of
// SIGINT, SIGTERM and SIGHUP, which removes them and then dies of the signal.
// Only async-signal-safe calls happen in the handler.
constexpr int max_temporaries = 1024;
inline const char* volatile temporaries[max_temporaries];
inline volatile std::sig_atomic_t count = 0;

inline void announce(const char* path) {
  if (count < max_temporaries) {
    temporaries[count] = path;
    count = count + 1;
  }
}

extern "C" inline void remove_temporaries_and_die(int signal) {
  for (std::sig_atomic_t k = 0; k < count; ++k) ::unlink(temporaries[k]);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

inline sigset_t handled() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

/// Installs the handler (once, at the start of main).
inline void install() {
  for (int s : {SIGINT, SIGTERM, SIGHUP}) std::signal(s, remove_temporaries_and_die);
}

} // namespace signals

/// A set of output files written all or nothing (File_transaction) whose
/// temporary files a signal removes; the signals wait while the files are
/// renamed into place.
class Output_transaction {
public:
  Output_transaction() { transaction_.announce_temporaries(signals::announce); }
  ~Output_transaction() { signals::count = 0; } // before the temporaries go

  template <class Writer>
  void add(const std::string& path, Writer&& write) {
    for (const auto& p : paths_)
      if (same_file(p, path)) throw phasemesh::Invalid_parameter("output " + path + " is also output " + p);
    transaction_.add(path, std::forward<Writer>(write));
    paths_.push_back(path);
  }

  void commit() {
    const sigset_t set = signals::handled();
    sigset_t previous;
    sigprocmask(SIG_BLOCK, &set, &previous);
    try {
      transaction_.commit();
    } catch (...) {
      sigprocmask(SIG_SETMASK, &previous, nullptr);
      throw;
    }
    signals::count = 0;
    sigprocmask(SIG_SETMASK, &previous, nullptr);
  }

private:
  phasemesh::internal::File_transaction transaction_;
  std::vector<std::string> paths_;
};

/// Throws Invalid_parameter if `output` is one of `inputs` (an output must
/// never replace what the run reads).
inline void check_not_input(const std::string& output, const std::vector<std::string>& inputs) {
  for (const auto& in : inputs)
    if (!in.empty() && same_file(output, in))
      throw phasemesh::Invalid_parameter("output " + output + " is the input " + in +
                                         "; write the result to another file");
}

/// The -o outputs of a subcommand: checked before any work, written to
/// temporary files, and renamed into place only when all are complete.
class Outputs {
public:
  explicit Outputs(std::vector<std::string> allowed) : allowed_(std::move(allowed)) {}

  void add_to(CLI::App& app) {
    app.add_option("-o,--output", paths_,
                   "output file; may repeat; the extension picks the format (" + allowed_list() +
                       ")")
        ->required();
  }

  /// Throws Invalid_parameter for an unknown extension, a missing folder, an
  /// output given twice (as the same file, links followed) or an output that
  /// is one of `inputs`.
  void check(const std::vector<std::string>& inputs) const {
    for (std::size_t k = 0; k < paths_.size(); ++k) {
      check_path(paths_[k]);
      check_not_input(paths_[k], inputs);
      for (std::size_t m = 0; m < k; ++m)
        if (same_file(paths_[m], paths_[k]))
          throw phasemesh::Invalid_parameter(paths_[m] == paths_[k]
                                                 ? "output " + paths_[k] + " is given twice"
                                                 : "outputs " + paths_[m] + " and " + paths_[k] +
                                                       " are the same file");
    }
  }

  /// Throws Invalid_parameter unless `p` has an allowed extension and lies in
  /// an existing folder.
  void check_path(const std::string& p) const {
    if (std::find(allowed_.begin(), allowed_.end(), extension(p)) == allowed_.end())
      throw phasemesh::Invalid_parameter("output " + p + ": unknown extension; use one of " +
                                         allowed_list());
    const auto parent = phasemesh::internal::resolved_path(p).parent_path();
    if (!std::filesystem::is_directory(parent))
      throw phasemesh::Invalid_parameter("output " + p + ": folder " + parent.string() +
                                         " does not exist");
    if (std::filesystem::is_directory(p))
      throw phasemesh::Invalid_parameter("output " + p + " is a folder");
  }

  /// Writes every output with write(path extension, stream), and every
  /// (path, bytes) of `extra` (pictures of the steps), then renames them all
  /// into place; on any failure nothing is changed.
  void write(const std::function<void(const std::string&, std::ostream&)>& writer,
             const std::vector<std::pair<std::string, std::string>>& extra = {}) const {
    Output_transaction transaction;
    for (const auto& p : paths_) transaction.add(p, [&](std::ostream& out) { writer(extension(p), out); });
    for (const auto& [path, bytes] : extra) transaction.add(path, [&](std::ostream& out) { out << bytes; });
    transaction.commit();
  }

  static std::string extension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e.empty() ? e : e.substr(1);
  }

private:
  std::string allowed_list() const {
    std::string s;
    for (const auto& a : allowed_) s += (s.empty() ? "." : ", .") + a;
    return s;
  }

  std::vector<std::string> allowed_;
  std::vector<std::string> paths_;
};

/// A skeleton file and the image it was made on: the image gets the
/// skeleton's physical size, and must have its pixel counts.
struct Skeleton_input {
  Mesh mesh;
  phasemesh::Label_image image{1, 1};
  phasemesh::Domain domain;

  static Skeleton_input read(const std::string& skeleton, const Image_options& image_options) {
    Skeleton_input in;
    const phasemesh::Skeleton_file_info info = phasemesh::read_skeleton_json(skeleton, in.mesh);
    in.image = image_options.read();
    if (in.image.width() != info.domain.pixels_x || in.image.height() != info.domain.pixels_y)
      throw phasemesh::Invalid_parameter(
          "the skeleton was made on a " + std::to_string(info.domain.pixels_x) + " x " +
          std::to_string(info.domain.pixels_y) + " pixel image, but " + image_options.path +
          " has " + std::to_string(in.image.width()) + " x " + std::to_string(in.image.height()) +
          " pixels");
    in.image.set_physical_size(info.domain.width, info.domain.height);
    in.domain = info.domain;
    return in;
  }
};

/// The --svg-fill option of subcommands that write pictures.
struct Picture_options {
  std::string fill = "pixels";
  double width_px = 800;

  void add_to(CLI::App& app) {
    app.add_option("--picture-width", width_px, "width of .svg and .png pictures in pixels (default 800)");
    app.add_option("--svg-fill", fill,
                   "what an .svg or .png output paints under the edges: pixels (the image), categories "
                   "(each element in its dominant category's colour) or homogeneity; default pixels");
  }

  phasemesh::Svg_options svg() const {
    phasemesh::Svg_options options;
    if (!(width_px >= 1 && width_px <= 16384))
      throw phasemesh::Invalid_parameter("--picture-width must be in [1, 16384]");
    options.width_px = width_px;
    if (fill == "pixels") options.fill = phasemesh::Svg_fill::pixels;
    else if (fill == "categories") options.fill = phasemesh::Svg_fill::categories;
    else if (fill == "homogeneity") options.fill = phasemesh::Svg_fill::homogeneity;
    else
      throw phasemesh::Invalid_parameter("unknown --svg-fill '" + fill +
                                         "': use pixels, categories or homogeneity");
    return options;
  }
};

/// Writes `mesh` in the format named by `extension`.
inline void write_mesh(const std::string& extension, std::ostream& out, const Mesh& mesh,
                       const phasemesh::Label_image& image, const phasemesh::Svg_options& svg = {}) {
  const phasemesh::Domain domain = phasemesh::domain_of(image);
  if (extension == "json")
    phasemesh::write_skeleton_json(out, mesh, domain);
  else if (extension == "vtu")
    phasemesh::write_vtu(out, mesh);
  else if (extension == "svg")
    phasemesh::write_svg(out, mesh, image, svg);
  else if (extension == "png")
    phasemesh::write_png(out, mesh, image, svg);
  else if (extension == "msh")
    phasemesh::write_gmsh(out, mesh);
  else if (extension == "inp")
    phasemesh::write_abaqus(out, mesh, domain);
  else
    throw phasemesh::Invalid_parameter("unknown output format ." + extension);
}

/// Measures every element of `mesh` against `runs`, stores the measures in
/// its face maps (so that .vtu and .svg outputs carry them) and returns them.
inline std::vector<phasemesh::Element_measure> measure(Mesh& mesh, const phasemesh::Category_runs& runs) {
  std::vector<phasemesh::Element_measure> measures = phasemesh::measure_elements(mesh, runs);
  phasemesh::assign_element_measures(mesh, measures);
  return measures;
}

/// The one-line JSON summary of a skeleton.
inline nlohmann::ordered_json summary(const Mesh& mesh,
                                      const std::vector<phasemesh::Element_measure>& measures,
                                      const phasemesh::Domain& domain, double seconds) {
  const phasemesh::Skeleton_statistics s = phasemesh::statistics_of(mesh, measures, domain);
  nlohmann::ordered_json j;
  j["nodes"] = s.nodes;
  j["elements"] = s.elements;
  j["triangles"] = s.triangles;
  j["quads"] = s.quads;
  j["illegal"] = s.illegal;
  j["homogeneity_index"] = s.homogeneity_index;
  j["mean_shape_energy"] = s.mean_shape_energy;
  j["max_shape_energy"] = s.max_shape_energy;
  j["min_angle_deg"] = s.min_angle_deg; // null when there is no legal element
  j["max_angle_deg"] = s.max_angle_deg;
  j["below_0.9"] = s.below_0_9;
  j["seconds"] = seconds;
  return j;
}

} // namespace phasemesh_tool

#endif // PHASEMESH_EXAMPLES_TOOL_H
