// fuzz/fuzz_tiff.cpp -- libFuzzer target: the tiff reader (scripts/fuzz runs it).
#include "fuzz_image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz_image(data, size, [](const std::uint8_t* d, std::size_t n, auto& sink) { phasemesh::internal::decode_tiff(d, n, sink); });
}
