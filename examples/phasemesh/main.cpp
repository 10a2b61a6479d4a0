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
#include "tool.h"

#include <phasemesh/grid_skeleton.h>
#include <phasemesh/version.h>

#include <phasemesh/io/skeleton_json.h>

#include <chrono>
#include <iomanip>
#include <limits>
#include <sstream>
#include <cstdio>
#include <iostream>
#include <map>

namespace {

using namespace phasemesh_tool;

int fail(const std::string& reason, int status) {
  std::string line = reason;
  std::replace(line.begin(), line.end(), '\n', ' ');
  std::cerr << "phasemesh: error: " << line << '\n';
  return status;
}

struct Grid_command {
  Image_options image;
  Outputs outputs{{"json", "vtu", "svg"}};
  Picture_options picture;
  std::size_t nx = 0, ny = 0;
  std::string triangles;

  void add_to(CLI::App& app) {
    auto* c = app.add_subcommand("grid", "a regular grid skeleton of quads or triangles");
    image.add_to(*c, true);
    c->add_option("--nx", nx, "number of elements along x")->required();
    c->add_option("--ny", ny, "number of elements along y")->required();
    c->add_option("--triangles", triangles,
                  "triangles instead of quads, cut by this arrangement: conservative, liberal, "
                  "moderate, middling or anarchic");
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
    outputs.check();
    phasemesh::Arrangement arrangement = phasemesh::Arrangement::moderate;
    if (!triangles.empty()) {
      const auto found = arrangements.find(triangles);
      if (found == arrangements.end())
        throw phasemesh::Invalid_parameter(
            "unknown arrangement '" + triangles +
            "': use conservative, liberal, moderate, middling or anarchic");
      arrangement = found->second;
    }
    const phasemesh::Label_image labels = image.read();
    const auto start = std::chrono::steady_clock::now();
    Mesh mesh;
    namespace np = phasemesh::parameters;
    phasemesh::make_grid_skeleton(mesh, phasemesh::domain_of(labels), nx, ny,
                                  np::element_shape(triangles.empty()
                                                        ? phasemesh::Element_shape::quadrilateral
                                                        : phasemesh::Element_shape::triangle)
                                      .arrangement(arrangement));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto measures = measure(mesh, phasemesh::Category_runs(labels));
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
    if (!csv.empty()) Outputs({"csv"}).check_path(csv);
    Mesh mesh;
    const phasemesh::Skeleton_file_info info = phasemesh::read_skeleton_json(skeleton, mesh);
    phasemesh::Label_image labels = image.read();
    if (labels.width() != info.domain.pixels_x || labels.height() != info.domain.pixels_y)
      throw phasemesh::Invalid_parameter(
          "the skeleton was made on a " + std::to_string(info.domain.pixels_x) + " x " +
          std::to_string(info.domain.pixels_y) + " pixel image, but " + image.path + " has " +
          std::to_string(labels.width()) + " x " + std::to_string(labels.height()) + " pixels");
    labels.set_physical_size(info.domain.width, info.domain.height);
    const auto start = std::chrono::steady_clock::now();
    const auto measures = phasemesh::measure_elements(mesh, phasemesh::Category_runs(labels));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!csv.empty())
      phasemesh::internal::write_file_atomically(csv, [&](std::ostream& out) {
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
    std::cout << summary(mesh, measures, info.domain, seconds).dump() << std::endl;
  }
};

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"phasemesh " PHASEMESH_VERSION_STRING
               ": finite-element meshes that follow the phases of a microstructure image"};
  app.require_subcommand(1);
  app.set_version_flag("--version", PHASEMESH_VERSION_STRING);
  Grid_command grid;
  grid.add_to(app);
  Stats_command stats;
  stats.add_to(app);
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
  } catch (const std::exception& e) {
    return fail(std::string("unexpected failure: ") + e.what(), 1);
  }
  return 0;
}
