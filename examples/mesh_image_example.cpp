// examples/mesh_image_example.cpp -- the finite-element mesh of a micrograph
// in a few lines: phasemesh's mesh at a homogeneity target with no triangle
// angle below 20 degrees, then a Gmsh file and a picture.
//
//   mesh_image_example [IMAGE [OUTPUT.msh [OUTPUT.png]]]
//
// With no arguments it meshes the bundled two_circles.png at homogeneity
// 0.99 with no element edge above 12 pixels and writes
// mesh_image_example.msh and mesh_image_example.png in the current folder,
// printing a line per stage through a visitor.
#include <phasemesh/io/fe_mesh.h>
#include <phasemesh/io/png_picture.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/mesh_image.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstddef>
#include <cstdio>
#include <iostream>
#include <string>

// The library never prints; a visitor does, here.
struct Print_stages : phasemesh::Mesh_image_visitor {
  template <class Mesh>
  void stage(const phasemesh::Mesh_image_stage& s, const Mesh&) {
    std::printf("%-12s %6zu nodes %6zu elements, homogeneity index %.4f, %.4f s\n", s.name.c_str(), s.nodes,
                s.elements, s.homogeneity_index, s.seconds);
  }
};

int main(int argc, char** argv) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  namespace params = phasemesh::parameters;
  const std::string image_path = argc > 1 ? argv[1] : PHASEMESH_DATA_DIR "/two_circles.png";
  const std::string msh = argc > 2 ? argv[2] : "mesh_image_example.msh";
  const std::string png = argc > 3 ? argv[3] : "mesh_image_example.png";
  try {
    const phasemesh::Label_image image = phasemesh::read_label_image(image_path);
    const phasemesh::Category_runs runs(image);
    phasemesh::Skeleton<Kernel> mesh;
    const phasemesh::Mesh_image_report report = phasemesh::mesh_image(
        mesh, runs, params::homogeneity(0.99).min_angle(20).max_size(12.0).visitor(Print_stages()));
    if (!phasemesh::is_valid_skeleton(mesh, runs.domain()) || report.homogeneity_index < 0.99 - 1e-12) {
      std::cerr << "mesh_image_example: the mesh is not valid or misses its target\n";
      return 1;
    }
    phasemesh::write_gmsh(msh, mesh);
    phasemesh::write_png(png, mesh, image);
    std::printf("%zu elements (%zu quads), homogeneity index %.4f, in %.3f s; wrote %s and %s\n",
                std::size_t(mesh.number_of_faces()), phasemesh::number_of_faces_of_degree(mesh, 4),
                report.homogeneity_index,
                report.seconds, msh.c_str(), png.c_str());
  } catch (const std::exception& e) {
    std::cerr << "mesh_image_example: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
