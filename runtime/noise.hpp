// Seeded, reproducible noise streams for the simulator.
//
// Seed derivation (documented in docs/runtime.md): a scenario seed s and a stream index i give the
// 64-bit engine seed splitmix64(s + (i + 1) · 0x9E3779B97F4A7C15). Stream 0 drives the plant's
// Brownian increments, stream 1 the measurement noise, stream 2 + j Monte-Carlo path j. Normal
// variates come from boost::random::normal_distribution (a ziggurat fixed by the Boost version) over
// std::mt19937_64 (whose output the C++ standard specifies). std::normal_distribution is not used: its
// algorithm differs between standard libraries, so the same seed would give different runs with
// libstdc++ and libc++.
#pragma once

#include <cstdint>
#include <random>

#include <boost/random/normal_distribution.hpp>

namespace sliver::runtime {

constexpr std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  return splitmix64(seed + (stream + 1) * 0x9E3779B97F4A7C15ULL);
}

enum NoiseStream : std::uint64_t { kProcessStream = 0, kMeasurementStream = 1, kFirstPathStream = 2 };

// Standard normal variates from one stream.
class NormalStream {
 public:
  NormalStream(std::uint64_t seed, std::uint64_t stream) : engine_(stream_seed(seed, stream)) {}
  double next() { return normal_(engine_); }

 private:
  std::mt19937_64 engine_;
  boost::random::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace sliver::runtime
