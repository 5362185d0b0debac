// The plant's own random numbers: every noise source of the plant (encoder noise and jitter, wind,
// geometry and zero-offset draws) takes its numbers from here, so that a run is reproduced bit for
// bit from its seed. std::*_distribution is implementation-defined (libstdc++ and libc++ give
// different numbers from the same engine), and std::log is not required to be correctly rounded,
// so both the generator and the normal sampling, including the logarithm it needs, are our own.
// Only IEEE-exact operations are used (+ - * /, sqrt, frexp), so the streams are identical on
// any IEEE-754 machine and standard library (given no contraction of a*b+c into FMA).
//
// Generator: xoshiro256** 1.0 (Blackman & Vigna, "Scrambled linear pseudorandom number
// generators", 2018), state seeded with splitmix64 (Steele, Lea & Flood 2014), as its authors
// recommend. Normal deviates: Marsaglia's polar method (Marsaglia & Bray 1964), which needs a
// logarithm and a square root only. Independent streams of one plant seed: stream_seed(seed, id).
#pragma once

#include <array>
#include <cstdint>

namespace zenith::plant {

/// splitmix64: a 64-bit mixer, used to seed xoshiro and to derive stream seeds.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  std::uint64_t next() noexcept;

 private:
  std::uint64_t state_;
};

/// Seed of stream `stream_id` of the plant seed `seed` (streams are statistically independent).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream_id) noexcept;

/// Natural logarithm from IEEE-exact operations only (frexp and a 12-term atanh series), within
/// 4 ulp of the correctly rounded value for finite x > 0; -inf at 0, NaN below 0 or for NaN.
double deterministic_log(double x) noexcept;

/// xoshiro256** with uniform and normal deviates. Never allocates, never throws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) noexcept;

  std::uint64_t next_u64() noexcept;
  /// Uniform in [0, 1), 53 random bits.
  double uniform01() noexcept;
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform01(); }
  /// Standard normal (polar method; the second deviate of each pair is kept for the next call).
  double normal() noexcept;
  /// Normal with mean 0 and standard deviation sigma.
  double normal(double sigma) noexcept { return sigma * normal(); }

 private:
  std::array<std::uint64_t, 4> s_{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace zenith::plant
