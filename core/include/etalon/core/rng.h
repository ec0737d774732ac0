// The project's one seeded random source: the same seed gives the same numbers on every platform and
// for every thread count (datasets, demos, property tests and benchmark scenes draw from it).
#pragma once

#include <cstdint>
#include <random>

namespace etalon {

// Portable random numbers: std::mt19937_64 is specified bit-exactly by the standard, but the standard
// distributions are not, so uniform and normal variates are computed here (53-bit uniforms, Box-Muller).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double Uniform();                      // [0, 1)
  double Uniform(double lo, double hi);  // [lo, hi)
  int UniformInt(int lo, int hi);        // [lo, hi], unbiased
  double Normal();                       // standard normal
  std::uint64_t Next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  bool hasSpare_ = false;
  double spare_ = 0;
};

// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix; stream seeds are built from it.
std::uint64_t SplitMix64(std::uint64_t x);

// A stream seed for (seed, kind, k, stream): distinct inputs give unrelated streams, so adding a stream
// (or a case) never shifts another one's draws.
std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t kind, std::uint64_t k, std::uint64_t stream);

}  // namespace etalon
