// examples/auto_skeleton_example.cpp -- the main job in a few lines: OOF2's
// Auto on a micrograph, then a Gmsh file and a picture.
//
//   auto_skeleton_example [IMAGE [OUTPUT.msh [OUTPUT.png]]]
//
// With no arguments it meshes the bundled ellipses484.png with the paper's
// parameters (maxscale 60, minscale 20 pixels, threshold 0.9) and writes
// auto_skeleton_example.msh and auto_skeleton_example.png in the current
// folder, printing a line per step through a visitor.
#include <phasemesh/auto_skeleton.h>
#include <phasemesh/io/fe_mesh.h>
#include <phasemesh/io/png_picture.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/is_valid_skeleton.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstddef>
#include <cstdio>
#include <iostream>
#include <string>

// The library never prints; a visitor does, here.
struct Print_steps : phasemesh::Auto_skeleton_visitor {
  template <class Mesh>
  void step(const phasemesh::Auto_step& s, const Mesh&) {
    std::printf("%-12s %6zu elements, homogeneity index %.4f, %.4f s\n", s.name.c_str(), s.elements,
                s.homogeneity_index, s.seconds);
  }
};

int main(int argc, char** argv) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  namespace params = phasemesh::parameters;
  const std::string image_path = argc > 1 ? argv[1] : PHASEMESH_DATA_DIR "/ellipses484.png";
  const std::string msh = argc > 2 ? argv[2] : "auto_skeleton_example.msh";
  const std::string png = argc > 3 ? argv[3] : "auto_skeleton_example.png";
  try {
    const phasemesh::Label_image image = phasemesh::read_label_image(image_path);
    const phasemesh::Category_runs runs(image);
    phasemesh::Skeleton<Kernel> mesh;
    const phasemesh::Auto_skeleton_report report = phasemesh::auto_skeleton(
        mesh, runs, params::maxscale(60.0).minscale(20.0).threshold(0.9).visitor(Print_steps()));
    if (!phasemesh::is_valid_skeleton(mesh, runs.domain())) {
      std::cerr << "auto_skeleton_example: the skeleton is not valid\n";
      return 1;
    }
    phasemesh::write_gmsh(msh, mesh);
    phasemesh::write_png(png, mesh, image);
    std::printf("%zu elements in %.3f s; wrote %s and %s\n", std::size_t(mesh.number_of_faces()), report.seconds,
                msh.c_str(), png.c_str());
  } catch (const phasemesh::Error& e) {
    std::cerr << "auto_skeleton_example: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
