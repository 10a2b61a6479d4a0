// phasemesh/internal/io/write_file.h -- writing a file so that a failure never
// leaves half of it: the content goes to a temporary file beside the target,
// which is renamed over the target only once it is complete. Not documented
// API.
#ifndef PHASEMESH_INTERNAL_IO_WRITE_FILE_H
#define PHASEMESH_INTERNAL_IO_WRITE_FILE_H

#include <phasemesh/exceptions.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>

#if defined(_WIN32)
#include <process.h>
#else
#include <unistd.h>
#endif

namespace phasemesh {
namespace internal {

inline unsigned long process_id() {
#if defined(_WIN32)
  return static_cast<unsigned long>(_getpid());
#else
  return static_cast<unsigned long>(getpid());
#endif
}

/// A temporary file beside `target`, removed on destruction unless committed.
class Temporary_file {
public:
  explicit Temporary_file(const std::string& target) : target_(target) {
    static std::atomic<unsigned long> counter{0};
    const std::filesystem::path t(target);
    const std::string name = "." + t.filename().string() + ".tmp" +
                             std::to_string(process_id()) +
                             "-" + std::to_string(counter++);
    path_ = (t.parent_path() / name).string();
  }
  Temporary_file(const Temporary_file&) = delete;
  Temporary_file& operator=(const Temporary_file&) = delete;
  ~Temporary_file() {
    if (!committed_) {
      std::error_code ec;
      std::filesystem::remove(path_, ec);
    }
  }

  const std::string& path() const { return path_; }
  const std::string& target() const { return target_; }

  /// Renames the temporary file over the target. Throws File_error.
  void commit() {
    std::error_code ec;
    std::filesystem::rename(path_, target_, ec);
    if (ec) throw File_error(target_, "cannot write: " + ec.message());
    committed_ = true;
  }

private:
  std::string target_;
  std::string path_;
  bool committed_ = false;
};

/// Writes `target` through write(std::ostream&) into a Temporary_file, which
/// is returned complete but not yet committed. Throws File_error if the file
/// cannot be created or written; whatever `write` throws is passed on. In
/// both cases nothing is left on disk.
template <class Writer>
void write_temporary(Temporary_file& file, Writer&& write) {
  std::ofstream out(file.path(), std::ios::binary | std::ios::trunc);
  if (!out) throw File_error(file.target(), std::string("cannot create: ") + std::strerror(errno));
  write(static_cast<std::ostream&>(out));
  out.flush();
  if (!out) throw File_error(file.target(), "cannot write (disk full?)");
  out.close();
  if (out.fail()) throw File_error(file.target(), "cannot close after writing");
}

/// Writes `target` atomically through write(std::ostream&).
template <class Writer>
void write_file_atomically(const std::string& target, Writer&& write) {
  Temporary_file file(target);
  write_temporary(file, std::forward<Writer>(write));
  file.commit();
}

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_WRITE_FILE_H
