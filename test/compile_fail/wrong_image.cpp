// Compile-fail test: an image type without category(i, j) given to
// auto_skeleton must stop with ImageSamplingTraits' sentence (and little
// more). With PHASEMESH_RIGHT_TYPE the same program uses a model and must
// compile: the harness itself is checked.
#include <phasemesh/auto_skeleton.h>
#include <phasemesh/image_sampling_archetype.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstddef>
#include <vector>

struct Buffer { // forgets category(i, j)
  std::size_t width() const { return 4; }
  std::size_t height() const { return 4; }
  std::size_t number_of_categories() const { return 2; }
  double physical_width() const { return 1; }
  double physical_height() const { return 1; }
};

int main() {
  phasemesh::Skeleton<CGAL::Exact_predicates_inexact_constructions_kernel> mesh;
#ifdef PHASEMESH_RIGHT_TYPE
  const phasemesh::Image_sampling_archetype image(4, 4, std::vector<std::size_t>(16, 0), 2, 1.0, 1.0);
#else
  const Buffer image;
#endif
  phasemesh::auto_skeleton(mesh, image);
}
