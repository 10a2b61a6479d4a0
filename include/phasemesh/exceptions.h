// phasemesh/exceptions.h -- the exception types that phasemesh throws.
//
// Every error that bad input can cause is reported by throwing one of these
// types, with a sentence that says what was wrong and what is allowed. The
// library never prints, never calls exit() and never aborts on user input.
// Programming errors (a violated precondition of a function) are reported by
// PHASEMESH_precondition (phasemesh/assertions.h) instead.
#ifndef PHASEMESH_EXCEPTIONS_H
#define PHASEMESH_EXCEPTIONS_H

#include <stdexcept>
#include <string>

namespace phasemesh {

/// Base class of every exception thrown by phasemesh.
class Error : public std::runtime_error {
public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// A parameter has a value outside its documented range (a negative size, a
/// grid with zero elements, an unknown arrangement, ...). Nothing was changed.
class Invalid_parameter : public Error {
public:
  explicit Invalid_parameter(const std::string& what) : Error(what) {}
};

/// A file could not be opened, read or written (missing, unreadable,
/// a directory, disk full, ...).
class File_error : public Error {
public:
  File_error(const std::string& path, const std::string& why)
    : Error(path + ": " + why), path_(path) {}
  const std::string& path() const noexcept { return path_; }
private:
  std::string path_;
};

/// A file or stream was read but its content is not valid: an unknown or
/// unsupported format, a truncated or corrupt image, a skeleton file with
/// missing keys, out-of-range indices or non-finite coordinates, ...
class Format_error : public Error {
public:
  explicit Format_error(const std::string& what) : Error(what) {}
};

/// A mesh does not satisfy what an algorithm needs (for example a face that
/// is neither a triangle nor a quadrilateral).
class Invalid_skeleton : public Error {
public:
  explicit Invalid_skeleton(const std::string& what) : Error(what) {}
};

} // namespace phasemesh

#endif // PHASEMESH_EXCEPTIONS_H
