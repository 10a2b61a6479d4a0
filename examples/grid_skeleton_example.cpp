// examples/grid_skeleton_example.cpp -- read a label image, lay a grid
// skeleton over it, check it, and write it as JSON.
//
//   grid_skeleton_example [IMAGE [OUTPUT.json]]
//
// With no arguments it uses the bundled OOF2 image small.ppm at a physical
// size of 20 x 20 (as OOF2's tests do) and writes grid_skeleton_example.json
// in the current folder.
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/is_valid_skeleton.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <iostream>
#include <string>

int main(int argc, char** argv) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  namespace params = phasemesh::parameters;
  const std::string image_path = argc > 1 ? argv[1] : PHASEMESH_DATA_DIR "/small.ppm";
  const std::string output = argc > 2 ? argv[2] : "grid_skeleton_example.json";
  try {
    phasemesh::Label_image image = phasemesh::read_label_image(image_path);
    image.set_physical_size(20, 20);

    phasemesh::Skeleton<Kernel> skeleton;
    phasemesh::make_grid_skeleton(skeleton, phasemesh::domain_of(image), 8, 8,
                                  params::element_shape(phasemesh::Element_shape::triangle)
                                      .arrangement(phasemesh::Arrangement::moderate));

    const phasemesh::Skeleton_check check = phasemesh::check_skeleton(skeleton, phasemesh::domain_of(image));
    std::cout << image.width() << " x " << image.height() << " pixels, "
              << image.number_of_categories() << " categories; skeleton: "
              << skeleton.number_of_vertices() << " nodes, " << skeleton.number_of_faces()
              << " elements, " << (check ? "valid" : "INVALID: " + check.problem) << '\n';
    phasemesh::write_skeleton_json(output, skeleton, phasemesh::domain_of(image));
    std::cout << "wrote " << output << '\n';
    return check && skeleton.number_of_faces() == 128 ? 0 : 1;
  } catch (const phasemesh::Error& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
