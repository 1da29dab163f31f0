#pragma once
/// @file
/// The project's random numbers: a 64-bit Mersenne Twister (its output is fixed by the C++
/// standard) and distributions computed here from its bits, so that the same seed gives the
/// same numbers with any standard library (std::*_distribution are implementation-defined).
#include <cmath>
#include <cstdint>
#include <random>

namespace graspga {

using Rng = std::mt19937_64;

/// Uniform in [0, 1) from 53 random bits.
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); }
inline double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }
/// Standard normal by Box-Muller (two uniforms per value).
inline double normal(Rng& rng) {
  double u1 = uniform01(rng);
  while (u1 <= 0) u1 = uniform01(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

/// Uniform in [0, 1) from one 64-bit draw, rounded to a double: x / 2^64, and just below 1
/// where x rounds up to 2^64. (What std::generate_canonical<double, 53> computes for a
/// 64-bit engine.)
inline double canonical01(Rng& rng) {
  const double u = static_cast<double>(rng()) * 0x1p-64;
  return u < 1.0 ? u : std::nextafter(1.0, 0.0);
}

/// Standard normal values by Marsaglia's polar method, two from each accepted pair (the
/// second kept for the next call), from canonical01. Written out here so that a stream is
/// the same with any standard library; it is the algorithm libstdc++'s
/// std::normal_distribution<double> uses, so streams made with it before are unchanged.
class PolarNormal {
 public:
  double operator()(Rng& rng) {
    if (saved_available_) {
      saved_available_ = false;
      return saved_;
    }
    double x, y, r2;
    do {
      x = 2.0 * canonical01(rng) - 1.0;
      y = 2.0 * canonical01(rng) - 1.0;
      r2 = x * x + y * y;
    } while (r2 > 1.0 || r2 == 0.0);
    const double mult = std::sqrt(-2 * std::log(r2) / r2);
    saved_ = x * mult;
    saved_available_ = true;
    return y * mult;
  }

 private:
  double saved_ = 0;
  bool saved_available_ = false;
};

}  // namespace graspga
