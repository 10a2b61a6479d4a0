// phasemesh/internal/io/read_file.h -- reading a whole file, with File_error
// for every way it can fail. Not documented API.
#ifndef PHASEMESH_INTERNAL_IO_READ_FILE_H
#define PHASEMESH_INTERNAL_IO_READ_FILE_H

#include <phasemesh/exceptions.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <fstream>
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw File_error(path, std::string("cannot open: ") + std::strerror(errno));
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
    throw File_error(path, "cannot read the file");
  // The rest, if the size was not known or the file grew.
  constexpr std::size_t chunk = std::size_t(1) << 16;
  while (in) {
    const std::size_t at = bytes.size();
    if (at > max_file_size) throw File_error(path, "is larger than phasemesh reads (4 GiB)");
    bytes.resize(at + chunk);
    in.read(reinterpret_cast<char*>(bytes.data() + at), std::streamsize(chunk));
    bytes.resize(at + std::size_t(in.gcount()));
  }
  if (in.bad()) throw File_error(path, "cannot read the file");
  return bytes;
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_READ_FILE_H
