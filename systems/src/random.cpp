#include "herd/systems/random.hpp"

#include <cassert>
#include <cmath>

namespace herd::systems {

std::uint64_t splitmix64(std::uint64_t& state) {
  state += 0x9e3779b97f4a7c15ULL;
  return mix64(state);
}

std::uint64_t mix64(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t hash_string(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t horse_seed(std::uint64_t run_seed, std::uint64_t serial) {
  // Two rounds of mixing so that neighbouring serials (and seeds) give unrelated horses.
  return mix64(mix64(run_seed ^ 0x6a09e667f3bcc909ULL) + serial * 0x9e3779b97f4a7c15ULL);
}

std::uint64_t stream_seed(std::uint64_t seed, std::string_view key) {
  return mix64(mix64(seed) ^ hash_string(key));
}

namespace {

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

Rng::Rng(std::uint64_t seed) {
  for (std::uint64_t& word : s_) word = splitmix64(seed);
  // splitmix64 is a bijection of a counter, so four consecutive outputs are never all zero.
}

Rng Rng::from_state(const std::array<std::uint64_t, 4>& state) {
  assert((state[0] | state[1] | state[2] | state[3]) != 0 &&
         "Rng::from_state: the all-zero state is a fixed point");
  Rng rng(0);
  rng.s_ = state;
  return rng;
}

std::uint64_t Rng::next_u64() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform01() {
  constexpr double two_pow_minus_53 = 1.0 / 9007199254740992.0;
  return static_cast<double>(next_u64() >> 11) * two_pow_minus_53;
}

double Rng::uniform(double min, double max) { return uniform01() * (max - min) + min; }

double Rng::normal() {
  // 1 − U keeps u1 in (0, 1] so the logarithm is finite.
  const double u1 = 1.0 - uniform01();
  const double u2 = uniform01();
  return box_muller(u1, u2).x1;
}

double Rng::normal(double mean, double sd) { return sd * normal() + mean; }

bool Rng::bernoulli(double p) { return uniform01() < p; }

NormalPair box_muller(double u1, double u2) {
  assert(u1 > 0.0 && u1 <= 1.0 && "box_muller: u1 must be in (0, 1]");
  const double radius = std::sqrt(-2.0 * math::log(u1));  // sqrt is correctly rounded by IEEE-754
  return {radius * math::cos_2pi(u2), radius * math::sin_2pi(u2)};
}

namespace math {

double log(double x) {
  assert(x > 0.0 && std::isfinite(x) && "math::log: argument must be positive and finite");
  int exponent = 0;
  double m = std::frexp(x, &exponent);  // exact: x = m·2^e, m ∈ [0.5, 1)
  constexpr double sqrt_half = 0.70710678118654752440;
  if (m < sqrt_half) {
    m *= 2.0;
    --exponent;
  }
  // m ∈ [√½, √2): ln m = 2·atanh(f), f = (m − 1)/(m + 1), |f| < 0.1716; terms to f^23 leave
  // an error below 2^-56.
  const double f = (m - 1.0) / (m + 1.0);
  const double f2 = f * f;
  double series = 1.0 / 23.0;
  for (int k = 21; k >= 1; k -= 2) series = series * f2 + 1.0 / static_cast<double>(k);
  const double log_m = 2.0 * f * series;
  // ln 2 split in two so that e·ln2_hi is exact for every double exponent.
  constexpr double ln2_hi = 6.93147180369123816490e-01;
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  const double e = static_cast<double>(exponent);
  return e * ln2_hi + (log_m + e * ln2_lo);
}

namespace {

// Taylor polynomials on |a| ≤ π/4: the first omitted terms are below 2^-55.
double sin_poly(double a) {
  const double a2 = a * a;
  double s = 1.0 / 1307674368000.0;  // 1/15!
  s = s * -a2 + 1.0 / 6227020800.0;  // 1/13!
  s = s * -a2 + 1.0 / 39916800.0;    // 1/11!
  s = s * -a2 + 1.0 / 362880.0;      // 1/9!
  s = s * -a2 + 1.0 / 5040.0;        // 1/7!
  s = s * -a2 + 1.0 / 120.0;         // 1/5!
  s = s * -a2 + 1.0 / 6.0;           // 1/3!
  s = s * -a2 + 1.0;
  return a * s;
}

double cos_poly(double a) {
  const double a2 = a * a;
  double c = 1.0 / 20922789888000.0;  // 1/16!
  c = c * -a2 + 1.0 / 87178291200.0;  // 1/14!
  c = c * -a2 + 1.0 / 479001600.0;    // 1/12!
  c = c * -a2 + 1.0 / 3628800.0;      // 1/10!
  c = c * -a2 + 1.0 / 40320.0;        // 1/8!
  c = c * -a2 + 1.0 / 720.0;          // 1/6!
  c = c * -a2 + 1.0 / 24.0;           // 1/4!
  c = c * -a2 + 0.5;                  // 1/2!
  c = c * -a2 + 1.0;
  return c;
}

// 2π·t = k·π/2 + a with k ∈ {0..3}, |a| ≤ π/4. Both subtractions are exact, so the reduction
// loses nothing for the t ∈ [0, 1) that Box–Muller passes.
struct Reduced {
  int quadrant;
  double angle;
};

Reduced reduce(double t) {
  assert(std::isfinite(t) && "math: argument must be finite");
  const double turns = t - std::floor(t);
  const double quarters = 4.0 * turns;
  const double k = std::floor(quarters + 0.5);
  constexpr double half_pi = 1.57079632679489661923;
  return {static_cast<int>(k) & 3, (quarters - k) * half_pi};
}

}  // namespace

double cos_2pi(double t) {
  const Reduced r = reduce(t);
  switch (r.quadrant) {
    case 0:
      return cos_poly(r.angle);
    case 1:
      return -sin_poly(r.angle);
    case 2:
      return -cos_poly(r.angle);
    default:
      return sin_poly(r.angle);
  }
}

double sin_2pi(double t) {
  const Reduced r = reduce(t);
  switch (r.quadrant) {
    case 0:
      return sin_poly(r.angle);
    case 1:
      return cos_poly(r.angle);
    case 2:
      return -sin_poly(r.angle);
    default:
      return -cos_poly(r.angle);
  }
}

}  // namespace math

}  // namespace herd::systems
