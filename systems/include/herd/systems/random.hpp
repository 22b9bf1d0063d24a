#pragma once
// Deterministic random numbers (seed 6.2): a small generator of our own (xoshiro256** seeded by
// splitmix64), uniform doubles from its top 53 bits, Box–Muller normals with our own log, sine
// and cosine, and string hashing for seed derivation. Nothing here calls std:: distributions or
// libm transcendentals, whose results differ between standard libraries: with IEEE-754 doubles
// and no floating-point contraction the same seed gives the same numbers on every platform.

#include <array>
#include <cstdint>
#include <string_view>

namespace herd::systems {

/// One step of splitmix64: advances `state` and returns the next output.
std::uint64_t splitmix64(std::uint64_t& state);

/// splitmix64's finaliser: a bijective 64-bit mix (avalanche) of `x`.
std::uint64_t mix64(std::uint64_t x);

/// FNV-1a 64-bit hash of `text`.
std::uint64_t hash_string(std::string_view text);

/// Seed of horse number `serial` in a run seeded with `run_seed`.
std::uint64_t horse_seed(std::uint64_t run_seed, std::uint64_t serial);

/// Seed of the stream called `key` (e.g. a parameter's JSON path) of the horse seeded `seed`.
std::uint64_t stream_seed(std::uint64_t seed, std::string_view key);

/// xoshiro256** (Blackman and Vigna), state filled from a 64-bit seed by splitmix64.
class Rng {
 public:
  /// A generator whose whole sequence is fixed by `seed`.
  explicit Rng(std::uint64_t seed);
  /// A generator with the given raw state (not all zero), for checking against reference vectors.
  static Rng from_state(const std::array<std::uint64_t, 4>& state);

  /// The next 64 random bits.
  std::uint64_t next_u64();
  /// Uniform in [0, 1): the top 53 bits scaled by 2^-53 (every value a multiple of 2^-53).
  double uniform01();
  /// Uniform in [min, max): x·(max − min) + min (seed 6.2.1).
  double uniform(double min, double max);
  /// Standard normal by Box–Muller (seed 6.2.2) from two uniform draws.
  double normal();
  /// Normal with the given mean and standard deviation: sd·Z + mean.
  double normal(double mean, double sd);
  /// True with probability p (one uniform draw compared with p).
  bool bernoulli(double p);

 private:
  std::array<std::uint64_t, 4> s_{};
};

/// The Box–Muller pair (X1, X2) = √(−2 ln u1)·(cos 2πu2, sin 2πu2) for u1 ∈ (0, 1], u2 ∈ [0, 1).
struct NormalPair {
  double x1 = 0.0;
  double x2 = 0.0;
};
/// Box–Muller transform of two uniforms (asserts u1 ∈ (0, 1]).
NormalPair box_muller(double u1, double u2);

/// Portable elementary functions (double precision, within a few ulp of the libm results, and
/// identical on every IEEE-754 platform).
namespace math {
/// Natural logarithm of x > 0.
double log(double x);
/// cos(2π·t).
double cos_2pi(double t);
/// sin(2π·t).
double sin_2pi(double t);
}  // namespace math

}  // namespace herd::systems
