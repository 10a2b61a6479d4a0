// phasemesh/internal/random.h -- the random numbers of the modifiers: a
// Mersenne twister with its own uniform, Gaussian and shuffle, so that the same
// seed gives the same mesh with every standard library (the std::
// distributions are not specified bit for bit). Not documented API.
#ifndef PHASEMESH_INTERNAL_RANDOM_H
#define PHASEMESH_INTERNAL_RANDOM_H

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace phasemesh {
namespace internal {

class Random {
public:
  explicit Random(unsigned int seed) : engine_(seed) {}

  /// Uniform in [0, 1), 53 bits.
  double uniform() {
    const std::uint64_t a = engine_() >> 5, b = engine_() >> 6;
    return (double(a) * 67108864.0 + double(b)) / 9007199254740992.0;
  }

  /// Standard normal (Box-Muller).
  double normal() {
    if (spare_) {
      spare_ = false;
      return spare_value_;
    }
    double u = 0;
    while (u <= 0) u = uniform();
    const double v = uniform(), r = std::sqrt(-2.0 * std::log(u)), a = 6.283185307179586 * v;
    spare_value_ = r * std::sin(a);
    spare_ = true;
    return r * std::cos(a);
  }

  /// An index in [0, n).
  std::size_t index(std::size_t n) { return std::size_t(uniform() * double(n)) % n; }

  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[index(i)]);
  }

private:
  std::mt19937 engine_;
  bool spare_ = false;
  double spare_value_ = 0;
};

} // namespace internal
} // namespace phasemesh

#endif // PHASEMESH_INTERNAL_RANDOM_H
