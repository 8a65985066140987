#pragma once
// Seed mixing for independent, order-free random streams (internal to the simulator).

#include <cstdint>

namespace vantage::sim::internal {

// SplitMix64 finaliser (Steele et al. 2014): a bijective avalanche mix of 64 bits.
inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Seed of stream `stream` derived from `seed`; distinct streams are statistically independent.
inline std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t stream) {
  return SplitMix64(SplitMix64(seed) ^ (stream * 0xD1B54A32D192ED03ULL + 1));
}

// Stream tags (fixed so that adding a stream never shifts another).
enum Stream : std::uint64_t {
  kTerrainStream = 1,
  kGrassStream = 2,
  kTexturelessStream = 3,
  kObjectStreamBase = 1000,  // + object index
  kVibrationStream = 10,
  kCameraStream = 20,
};

}  // namespace vantage::sim::internal
