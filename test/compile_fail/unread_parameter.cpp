// Compile-fail test: a named parameter that the function does not read
// (Smooth's iterations are set by iteration_control; only Anneal reads
// delta) must stop the compilation with the check's sentence (and little
// more). With PHASEMESH_RIGHT_TYPE the same call with Smooth's own names
// must compile: the harness itself is checked.
#include <phasemesh/smooth.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
namespace params = phasemesh::parameters;

void run(phasemesh::Skeleton<K>& mesh, const phasemesh::Category_runs& runs) {
#ifdef PHASEMESH_RIGHT_TYPE
  phasemesh::smooth(mesh, runs, params::iteration_control(phasemesh::Iteration_control::fixed(50)).random_seed(3));
#else
  phasemesh::smooth(mesh, runs, params::number_of_iterations(50).delta(3.0));
#endif
}

int main() {}
