// phasemesh/internal/io/write_file.h -- writing files so that a failure never
// leaves half of one, or some of a set: the content goes to a temporary file
// beside the target, which is renamed over the target only once it is
// complete; a File_transaction renames a whole set of files only when all are
// complete, and puts back what it replaced if a rename fails. Not documented
// API.
//
// Details every writer of phasemesh keeps:
// - a target that is a symbolic link is written through the link (the link
//   stays, the file it names is replaced);
// - a target that exists keeps its permission bits;
// - on POSIX systems, a File_transaction commits under an exclusive flock of
//   each target's folder, so that two processes committing to the same paths
//   leave one process's whole set, never a mix.
#ifndef PHASEMESH_INTERNAL_IO_WRITE_FILE_H
#define PHASEMESH_INTERNAL_IO_WRITE_FILE_H

#include <phasemesh/exceptions.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#if defined(_WIN32)
#include <process.h>
#else
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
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

/// The file `path` names once symbolic links are followed (the path itself
/// when it is not a link; a dangling link gives the path it points to).
/// Throws File_error on a loop of links.
inline std::filesystem::path resolved_path(const std::filesystem::path& path) {
  std::filesystem::path p = std::filesystem::absolute(path);
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!std::filesystem::is_symlink(std::filesystem::symlink_status(p, ec))) {
      const std::filesystem::path canonical = std::filesystem::weakly_canonical(p, ec);
      return ec ? p.lexically_normal() : canonical;
    }
    const std::filesystem::path link = std::filesystem::read_symlink(p, ec);
    if (ec) throw File_error(path.string(), "cannot follow the link: " + ec.message());
    p = link.is_absolute() ? link : (p.parent_path() / link);
  }
  throw File_error(path.string(), "too many levels of symbolic links");
}

/// A temporary file beside `target` (beside the file a link names), removed
/// on destruction unless committed.
class Temporary_file {
public:
  explicit Temporary_file(const std::string& target)
      : target_(target), destination_(resolved_path(target).string()) {
    static std::atomic<unsigned long> counter{0};
    const std::filesystem::path t(destination_);
    const std::string name = "." + t.filename().string() + ".tmp" + std::to_string(process_id()) + "-" +
                             std::to_string(counter++);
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
  /// The path as given.
  const std::string& target() const { return target_; }
  /// The file that commit() replaces: target() with links followed.
  const std::string& destination() const { return destination_; }

  /// Gives the temporary file the permission bits of an existing
  /// destination, then renames it over the destination. Throws File_error.
  void commit() {
    keep_mode();
    std::error_code ec;
    std::filesystem::rename(path_, destination_, ec);
    if (ec) throw File_error(target_, "cannot write: " + ec.message());
    committed_ = true;
  }

  /// Gives the temporary file the permission bits of an existing
  /// destination (nothing if there is none).
  void keep_mode() const {
    std::error_code ec;
    const auto status = std::filesystem::status(destination_, ec);
    if (!ec && std::filesystem::is_regular_file(status))
      std::filesystem::permissions(path_, status.permissions(), std::filesystem::perm_options::replace, ec);
  }

private:
  std::string target_;
  std::string destination_;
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

/// A set of files written all or nothing: add() writes each to a temporary
/// file; commit() renames them all into place, or, if a rename fails, puts
/// back every file it had replaced (and removes the ones it had created)
/// before it throws. Destroying an uncommitted transaction removes its
/// temporary files.
class File_transaction {
public:
  /// Writes `target` through write(std::ostream&) to a temporary file.
  /// Throws File_error (see write_temporary); the files added before stay
  /// pending.
  template <class Writer>
  void add(const std::string& target, Writer&& write) {
    auto file = std::make_unique<Temporary_file>(target);
    if (announce_) announce_(file->path().c_str());
    try {
      write_temporary(*file, std::forward<Writer>(write));
    } catch (...) {
      failed_.push_back(std::move(file)); // kept until the end: announce_ may still hold its path
      throw;
    }
    files_.push_back(std::move(file));
  }

  /// Calls announce(path) with each temporary file's path before it is
  /// created; the pointer stays valid as long as the transaction (for a
  /// signal handler that must remove the temporary files).
  void announce_temporaries(void (*announce)(const char*)) { announce_ = announce; }

  /// Renames every temporary file over its destination. Throws File_error,
  /// with every destination as it was before.
  void commit() {
    Folder_locks locks(files_);
    struct Replaced {
      std::string destination, backup; // backup empty: the destination did not exist
    };
    std::vector<Replaced> done;
    try {
      for (auto& f : files_) {
        Replaced r{f->destination(), {}};
        std::error_code ec;
        if (std::filesystem::is_directory(f->destination(), ec))
          throw File_error(f->target(), "cannot write: it is a folder");
        if (std::filesystem::exists(std::filesystem::symlink_status(f->destination(), ec))) {
          r.backup = f->path() + ".old";
          std::filesystem::create_hard_link(f->destination(), r.backup, ec);
          if (ec) { // a file system without hard links: move it aside instead
            ec.clear();
            std::filesystem::rename(f->destination(), r.backup, ec);
            if (ec) throw File_error(f->target(), "cannot replace: " + ec.message());
          }
        }
        try {
          f->commit();
        } catch (...) {
          if (!r.backup.empty()) restore(r.destination, r.backup);
          throw;
        }
        done.push_back(std::move(r));
      }
    } catch (...) {
      for (auto r = done.rbegin(); r != done.rend(); ++r) {
        std::error_code ec;
        if (r->backup.empty()) std::filesystem::remove(r->destination, ec);
        else restore(r->destination, r->backup);
      }
      throw;
    }
    for (const auto& r : done)
      if (!r.backup.empty()) {
        std::error_code ec;
        std::filesystem::remove(r.backup, ec);
      }
  }

private:
  static void restore(const std::string& destination, const std::string& backup) {
    std::error_code ec;
    std::filesystem::rename(backup, destination, ec);
  }

  /// Exclusive flocks of the destinations' folders, taken in a fixed order
  /// (by device and inode) so that two transactions cannot deadlock.
  class Folder_locks {
  public:
    explicit Folder_locks(const std::vector<std::unique_ptr<Temporary_file>>& files) {
#if !defined(_WIN32)
      struct Folder {
        dev_t device;
        ino_t inode;
        std::string path;
      };
      std::vector<Folder> folders;
      for (const auto& f : files) {
        const std::string folder = std::filesystem::path(f->destination()).parent_path().string();
        struct stat s;
        if (::stat(folder.c_str(), &s) == 0) folders.push_back({s.st_dev, s.st_ino, folder});
      }
      std::sort(folders.begin(), folders.end(), [](const Folder& a, const Folder& b) {
        return a.device != b.device ? a.device < b.device : a.inode < b.inode;
      });
      folders.erase(std::unique(folders.begin(), folders.end(),
                                [](const Folder& a, const Folder& b) {
                                  return a.device == b.device && a.inode == b.inode;
                                }),
                    folders.end());
      for (const auto& folder : folders) {
        const int fd = ::open(folder.path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (fd < 0) continue; // a folder that cannot be opened cannot be locked; the renames say more
        while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
        }
        fds_.push_back(fd);
      }
#else
      (void)files;
#endif
    }
    Folder_locks(const Folder_locks&) = delete;
    Folder_locks& operator=(const Folder_locks&) = delete;
    ~Folder_locks() {
#if !defined(_WIN32)
      for (int fd : fds_) ::close(fd); // closing releases the lock
#endif
    }

  private:
    std::vector<int> fds_;
  };

  std::vector<std::unique_ptr<Temporary_file>> files_;
  std::vector<std::unique_ptr<Temporary_file>> failed_;
  void (*announce_)(const char*) = nullptr;
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_IO_WRITE_FILE_H
