#pragma once

#include <cstdint>
#include <random>

namespace trigrasp {

// The project's one generator type. std::mt19937_64 is fully specified by the standard, and the
// helpers below avoid std::uniform_*_distribution (whose output is implementation defined), so a
// seed gives the same numbers with any standard library.
using Rng = std::mt19937_64;

// A generator for stream `stream` of seed `seed` (e.g. one per restart), mixed with SplitMix64 so
// that neighbouring seeds and streams give unrelated sequences.
Rng StreamRng(std::uint64_t seed, std::uint64_t stream);

// Uniform in [0, 1), 53 random bits.
double Uniform01(Rng& rng);

// Uniform integer in [0, n), n > 0, without modulo bias.
int UniformInt(Rng& rng, int n);

// Standard normal (Box-Muller on Uniform01).
double StandardNormal(Rng& rng);

}  // namespace trigrasp
