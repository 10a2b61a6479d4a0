// fuzz/fuzz_skeleton_json.cpp -- libFuzzer target: the JSON skeleton reader.
// A file it accepts is a skeleton (the reader runs check_skeleton, illegal
// elements allowed): check_skeleton must agree, the mesh must write back,
// and one modifier, chosen by the input's length, must run on it over an
// image of the file's pixel counts without a crash (a phasemesh::Error is a
// clean refusal).
#include <phasemesh/fix_illegal_elements.h>
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/label_image.h>
#include <phasemesh/refine.h>
#include <phasemesh/relax.h>
#include <phasemesh/skeleton.h>
#include <phasemesh/skeleton_statistics.h>
#include <phasemesh/smooth.h>
#include <phasemesh/swap_edges.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using Mesh = phasemesh::Skeleton<CGAL::Exact_predicates_inexact_constructions_kernel>;
  namespace np = phasemesh::parameters;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Mesh mesh;
  phasemesh::Skeleton_file_info info;
  try {
    info = phasemesh::read_skeleton_json(in, mesh);
  } catch (const phasemesh::Error&) {
    return 0;
  }
  if (!phasemesh::check_skeleton(mesh, info.domain, np::illegal_elements_allowed(true))) __builtin_trap();
  std::ostringstream out;
  phasemesh::write_skeleton_json(out, mesh, info.domain);
  const phasemesh::Domain& d = info.domain;
  if (d.pixels_x * d.pixels_y > (std::size_t(1) << 16) || mesh.number_of_faces() > 2000) return 0;
  std::vector<phasemesh::Label_image::Category> c(d.pixels_x * d.pixels_y);
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = ((k % d.pixels_x) * 7 / d.pixels_x + (k / d.pixels_x) * 5 / d.pixels_y) % 2;
  phasemesh::Label_image image(d.pixels_x, d.pixels_y, c);
  try {
    image.set_physical_size(d.width, d.height);
    const phasemesh::Category_runs runs(image);
    phasemesh::skeleton_statistics(mesh, runs);
    switch (size % 5) {
    case 0: phasemesh::smooth(mesh, runs); break;
    case 1: phasemesh::fix_illegal_elements(mesh, runs); break;
    case 2: phasemesh::refine(mesh, runs, np::minlength(0.0)); break;
    case 3: phasemesh::swap_edges(mesh, runs); break;
    default: phasemesh::relax(mesh, runs); break;
    }
  } catch (const phasemesh::Error&) {
    return 0;
  }
  // Modifiers other than fix_illegal_elements leave a legal skeleton legal.
  if (!phasemesh::check_skeleton(mesh, info.domain, np::illegal_elements_allowed(true))) __builtin_trap();
  return 0;
}
