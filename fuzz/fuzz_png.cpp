// fuzz/fuzz_png.cpp -- libFuzzer target: the png reader (scripts/fuzz runs it).
#include "fuzz_image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz_image(data, size, [](const std::uint8_t* d, std::size_t n, auto& sink) { phasemesh::internal::decode_png(d, n, sink); });
}
