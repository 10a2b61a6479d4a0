// phasemesh/internal/rollback.h -- the strong exception guarantee of the
// modifiers: a copy of the mesh taken on entry is moved back if the modifier
// leaves by an exception (a bad parameter found late, std::bad_alloc, a
// visitor that throws).
//
//   internal::Rollback<Mesh> rollback(mesh);   // first line of a modifier
//
// The copy costs one pass over the mesh and its property maps. After a
// rollback the mesh's content (connectivity, points, every property) is as
// before the call; like after refine, property map handles taken before the
// call must be fetched again (the arrays are the copy's).
#ifndef PHASEMESH_INTERNAL_ROLLBACK_H
#define PHASEMESH_INTERNAL_ROLLBACK_H

#include <exception>
#include <utility>

namespace phasemesh {
namespace internal {

template <class Mesh>
class Rollback {
public:
  explicit Rollback(Mesh& mesh) : mesh_(mesh), backup_(mesh), uncaught_(std::uncaught_exceptions()) {}
  Rollback(const Rollback&) = delete;
  Rollback& operator=(const Rollback&) = delete;
  ~Rollback() {
    if (std::uncaught_exceptions() > uncaught_) mesh_ = std::move(backup_);
  }

private:
  Mesh& mesh_;
  Mesh backup_;
  int uncaught_;
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_ROLLBACK_H
