// fuzz/fuzz_skeleton_json.cpp -- libFuzzer target: the JSON skeleton reader.
// A file it accepts must give a mesh that check_skeleton can examine (valid
// or not: the reader checks the format, not the geometry) and that writes
// back.
#include <phasemesh/io/skeleton_json.h>
#include <phasemesh/is_valid_skeleton.h>
#include <phasemesh/skeleton.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using Mesh = phasemesh::Skeleton<CGAL::Exact_predicates_inexact_constructions_kernel>;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Mesh mesh;
  try {
    const phasemesh::Skeleton_file_info info = phasemesh::read_skeleton_json(in, mesh);
    phasemesh::check_skeleton(mesh, info.domain);
    std::ostringstream out;
    phasemesh::write_skeleton_json(out, mesh, info.domain);
  } catch (const phasemesh::Error&) {
  }
  return 0;
}
