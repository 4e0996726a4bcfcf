#pragma once
// The engine's random draws, defined here and not by the standard library. The output of
// std::mt19937_64 is fixed by the C++ standard, but std::uniform_real_distribution and
// std::shuffle are not (libstdc++ and libc++ draw differently), so the same run id would
// place agents differently under another toolchain. Every draw below is a function of the
// generator's 64-bit outputs alone.

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace sweep::engine {

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : generator_(seed) {}

  /// Uniform on [0, 1): the top 53 bits of one output, scaled by 2^-53 (exact in a double).
  double uniform() { return static_cast<double>(generator_() >> 11) * 0x1.0p-53; }

  /// Uniform integer on [0, bound), bound >= 1, without modulo bias: outputs below
  /// 2^64 mod bound are rejected, so the accepted range is a whole number of periods.
  std::uint64_t below(std::uint64_t bound) {
    const std::uint64_t rejected = (0 - bound) % bound;  // 2^64 mod bound
    for (;;) {
      const std::uint64_t x = generator_();
      if (x >= rejected) return x % bound;
    }
  }

  /// Fisher-Yates (Knuth's algorithm P): position i swaps with a uniform j in [0, i].
  template <class T>
  void shuffle(std::vector<T>& items) {
    for (std::size_t i = items.size(); i > 1; --i) {
      const std::size_t j = static_cast<std::size_t>(below(i));
      std::swap(items[i - 1], items[j]);
    }
  }

 private:
  std::mt19937_64 generator_;
};

}  // namespace sweep::engine
