// phasemesh/internal/oof_random.h -- OOF3D's random numbers, reproduced so
// that refinements visit elements in OOF3D's order and number their nodes
// and elements as OOF3D does: glibc's random() with a 128-byte state
// (initstate(seed, state, 128): the additive feedback generator of degree 31
// and separation 3, its table filled by 16807 x mod 2^31 - 1 and 310 outputs
// discarded), and OOF's shuffle, a copy of libstdc++'s old
// std::random_shuffle (for i = 1 .. n - 1 swap a[i] with a[random() % (i + 1)]).
// Not documented API.
#ifndef PHASEMESH_INTERNAL_OOF_RANDOM_H
#define PHASEMESH_INTERNAL_OOF_RANDOM_H

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {

class Oof_random {
public:
  explicit Oof_random(unsigned int seed) {
    std::int32_t word = std::int32_t(seed == 0 ? 1 : seed);
    table_[0] = std::uint32_t(word);
    for (int i = 1; i < 31; ++i) {
      // 16807 * word mod (2^31 - 1) without overflow (Schrage's method).
      const std::int32_t hi = word / 127773, lo = word % 127773;
      word = 16807 * lo - 2836 * hi;
      if (word < 0) word += 2147483647;
      table_[i] = std::uint32_t(word);
    }
    front_ = 3;
    rear_ = 0;
    for (int i = 0; i < 310; ++i) next();
  }

  /// The next value of glibc's random(), in [0, 2^31).
  std::uint32_t next() {
    table_[front_] += table_[rear_];
    const std::uint32_t result = (table_[front_] >> 1) & 0x7fffffffu;
    front_ = (front_ + 1) % 31;
    rear_ = (rear_ + 1) % 31;
    return result;
  }

  /// OOF's shuffle (no number is drawn for fewer than two items).
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = 1; i < v.size(); ++i) std::swap(v[i], v[next() % (i + 1)]);
  }

private:
  std::uint32_t table_[31];
  int front_, rear_;
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_OOF_RANDOM_H
