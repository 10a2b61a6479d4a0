// Compile-fail test: a mesh of 3D points given to make_grid_skeleton must
// stop with SkeletonMesh's sentence (and little more). With
// PHASEMESH_RIGHT_TYPE the same program uses phasemesh::Skeleton and must
// compile: the harness itself is checked.
#include <phasemesh/grid_skeleton.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

int main() {
#ifdef PHASEMESH_RIGHT_TYPE
  phasemesh::Skeleton<K> mesh;
#else
  CGAL::Surface_mesh<K::Point_3> mesh;
#endif
  phasemesh::Domain domain;
  domain.width = domain.height = 1;
  domain.pixels_x = domain.pixels_y = 10;
  phasemesh::make_grid_skeleton(mesh, domain, 4, 4);
}
