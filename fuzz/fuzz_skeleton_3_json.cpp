// fuzz/fuzz_skeleton_3_json.cpp -- libFuzzer target: the 3D JSON skeleton
// reader. A file it accepts is a skeleton (the reader runs check_skeleton_3,
// illegal elements allowed): check_skeleton_3 must agree, the skeleton must
// write back and read again to the same nodes and elements, and Refine,
// Snap Refine, Anneal, Smooth, Snap Nodes or Surface Smooth, chosen by the
// input's length, must run on it over a volume of the file's voxel counts
// without a crash (a phasemesh::Error is a clean refusal) and leave a valid
// skeleton.
#include <phasemesh/anneal_3.h>
#include <phasemesh/category_volumes_3.h>
#include <phasemesh/io/skeleton_3_json.h>
#include <phasemesh/is_valid_skeleton_3.h>
#include <phasemesh/label_volume_3.h>
#include <phasemesh/refine_3.h>
#include <phasemesh/skeleton_3.h>
#include <phasemesh/smooth_3.h>
#include <phasemesh/snap_nodes_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  namespace np = phasemesh::parameters;
  phasemesh::Skeleton_3<K> skeleton;
  phasemesh::Skeleton_3_file_info info;
  try {
    skeleton = phasemesh::read_skeleton_3_json_text<K>(std::string(reinterpret_cast<const char*>(data), size), &info);
  } catch (const phasemesh::Error&) {
    return 0;
  }
  if (!phasemesh::check_skeleton_3(skeleton, np::illegal_elements_allowed(true))) __builtin_trap();
  std::ostringstream out;
  phasemesh::write_skeleton_3_json(out, skeleton, &info);
  const auto again = phasemesh::read_skeleton_3_json_text<K>(out.str());
  if (again.number_of_nodes() != skeleton.number_of_nodes() || again.elements() != skeleton.elements())
    __builtin_trap();
  for (std::uint32_t n = 0; n < skeleton.number_of_nodes(); ++n)
    if (again.point(n) != skeleton.point(n)) __builtin_trap();
  std::size_t n[3];
  for (int a = 0; a < 3; ++a) n[a] = info.isize[a] ? info.isize[a] : 4;
  if (n[0] * n[1] * n[2] > (std::size_t(1) << 12) || skeleton.number_of_elements() > 64) return 0;
  std::vector<phasemesh::Label_volume_3::Category> c(n[0] * n[1] * n[2]);
  for (std::size_t v = 0; v < c.size(); ++v)
    c[v] = ((v % n[0]) * 5 / n[0] + (v / n[0] % n[1]) * 3 / n[1] + (v / (n[0] * n[1])) * 2 / n[2]) % 2;
  try {
    phasemesh::Label_volume_3 volume(n[0], n[1], n[2], c);
    volume.set_physical_size(CGAL::to_double(skeleton.size()[0]), CGAL::to_double(skeleton.size()[1]),
                             CGAL::to_double(skeleton.size()[2]));
    const phasemesh::Voxel_runs_3 runs(volume);
    using T = phasemesh::Refinement_targets_3;
    const auto once = phasemesh::Iteration_control::fixed(1);
    switch (size % 6) {
    case 0: phasemesh::refine_3(skeleton, runs, np::refinement_targets(T::heterogeneous_elements(0.9))); break;
    case 1: phasemesh::snap_refine_3(skeleton, runs, np::refinement_targets(T::heterogeneous_elements(0.9))); break;
    case 2: phasemesh::anneal_3(skeleton, runs, np::iteration_control(once)); break;
    case 3: phasemesh::smooth_3(skeleton, runs, np::iteration_control(once)); break;
    case 4: phasemesh::snap_nodes_3(skeleton, runs); break;
    default: phasemesh::surface_smooth_3(skeleton, runs, np::iteration_control(once)); break;
    }
  } catch (const phasemesh::Error&) {
    return 0;
  }
  if (!phasemesh::check_skeleton_3(skeleton, np::illegal_elements_allowed(true))) __builtin_trap();
  return 0;
}
