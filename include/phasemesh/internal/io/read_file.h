// phasemesh/internal/io/read_file.h -- reading a whole file, with File_error
// for every way it can fail. Not documented API.
#ifndef PHASEMESH_INTERNAL_IO_READ_FILE_H
#define PHASEMESH_INTERNAL_IO_READ_FILE_H

#include <phasemesh/exceptions.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <system_error>
#include <filesystem>
#include <vector>

namespace phasemesh {
namespace internal {

/// The largest file phasemesh reads (4 GiB).
constexpr std::uintmax_t max_file_size = std::uintmax_t(1) << 32;

/// The bytes of the file at `path`, read to its end: a file whose size the
/// system does not know in advance (a /proc file, a pipe, a device) is read
/// until it ends, up to max_file_size. Throws File_error.
inline std::vector<unsigned char> read_file_bytes(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw File_error(path, "no such file");
  if (std::filesystem::is_directory(status)) throw File_error(path, "is a directory, not a file");
  std::uintmax_t size = 0;
  if (std::filesystem::is_regular_file(status)) {
    size = std::filesystem::file_size(path, ec);
    if (ec) throw File_error(path, "cannot determine the file size");
    if (size > max_file_size) throw File_error(path, "is larger than phasemesh reads (4 GiB)");
  }
  // C stdio rather than an ifstream: a program's first ifstream costs a
  // millisecond of locale set-up, more than reading a small image.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!in) throw File_error(path, std::string("cannot open: ") + std::strerror(errno));
  // Read to the end whatever the size said (one byte of room beyond it, so
  // that a file of the size it had ends in the first read).
  constexpr std::size_t chunk = std::size_t(1) << 16;
  std::vector<unsigned char> bytes(size > 0 ? static_cast<std::size_t>(size) + 1 : chunk);
  std::size_t at = 0;
  for (;;) {
    if (at == bytes.size()) {
      if (at > max_file_size) throw File_error(path, "is larger than phasemesh reads (4 GiB)");
      bytes.resize(at + chunk);
    }
    const std::size_t n = std::fread(bytes.data() + at, 1, bytes.size() - at, in.get());
    at += n;
    if (n == 0) break;
  }
  if (std::ferror(in.get())) throw File_error(path, "cannot read the file");
  bytes.resize(at);
  return bytes;
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_READ_FILE_H
