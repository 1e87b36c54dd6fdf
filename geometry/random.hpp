#pragma once
// Seeded, platform-independent random numbers: SplitMix64 mixing and uniform doubles from the
// top 53 bits of a 64-bit engine's draw.

#include <concepts>
#include <cstdint>

namespace cagebench {

// The SplitMix64 finaliser of x + 0x9E3779B97F4A7C15: a well-mixed 64-bit function of x.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The SplitMix64 generator: each draw advances the state by 0x9E3779B97F4A7C15 and returns the
// mixed state. A 64-bit uniform random bit generator.
class SplitMix64 {
 public:
  using result_type = std::uint64_t;
  explicit constexpr SplitMix64(std::uint64_t state) : state_(state) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type(0); }
  // The next draw.
  constexpr result_type operator()() {
    const std::uint64_t value = splitmix64(state_);
    state_ += 0x9E3779B97F4A7C15ull;
    return value;
  }

 private:
  std::uint64_t state_;
};

// A uniform double in [0, 1) from the top 53 bits of one draw of a 64-bit engine (such as
// std::mt19937_64): the same sequence on every platform, unlike std::uniform_real_distribution.
template <class Engine>
requires std::same_as<typename Engine::result_type, std::uint64_t>
double uniform01(Engine& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

}  // namespace cagebench
