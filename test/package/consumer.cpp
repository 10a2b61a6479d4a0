// A program built against the installed phasemesh package.
#include <phasemesh/grid_skeleton.h>
#include <phasemesh/io/read_image.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/relax.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  phasemesh::Label_image image = phasemesh::read_label_image(argv[1]);
  image.set_physical_size(20, 20);
  phasemesh::Skeleton<CGAL::Exact_predicates_exact_constructions_kernel> mesh;
  phasemesh::make_grid_skeleton(mesh, phasemesh::domain_of(image), 8, 8);
  phasemesh::relax(mesh, phasemesh::Category_runs(image), phasemesh::parameters::gamma(0.1)); // links phasemesh::relax
  const bool valid = phasemesh::is_valid_skeleton(mesh, phasemesh::domain_of(image));
  std::cout << mesh.number_of_vertices() << ' ' << mesh.number_of_faces() << ' '
            << (valid ? "valid" : "invalid") << '\n';
  return valid ? 0 : 1;
}
