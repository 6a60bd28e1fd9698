// Counter-based random numbers: the n-th draw of stream (seed, key) is a pure function of its
// arguments, so work split across threads in any way yields the same values (DESIGN.md: same input
// and seed -> same bytes with any thread count). Sequential algorithms (RANSAC) use a seeded
// std::mt19937_64 instead; this is for per-element randomness inside parallel loops.
#pragma once

#include <cmath>
#include <cstdint>

namespace twin {

// SplitMix64 finalizer (Steele, Lea, Flood 2014): a bijective 64-bit mix with full avalanche.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A small generator for one element: seeded from (seed, key), e.g. key = station * 2^40 + cell.
class CounterRng {
 public:
  CounterRng(std::uint64_t seed, std::uint64_t key) : state_(splitmix64(seed ^ splitmix64(key))) {}

  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    return splitmix64(state_);
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  // Standard normal by Box-Muller; one value per call keeps the stream position simple.
  double normal() {
    double u1 = uniform();
    const double u2 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace twin
