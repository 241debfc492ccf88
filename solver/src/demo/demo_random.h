// Private: the demo generator's random numbers. std::mt19937_64 is specified bit for bit by
// the standard, the std:: distributions are not, so the conversions to uniform and normal
// variates are ours: the same seed gives the same dataset on every standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace viewaware::internal {

class DemoRandom {
 public:
  explicit DemoRandom(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1), 53 random bits.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  // Uniform integer in [lo, hi].
  int UniformInt(int lo, int hi) {
    const double span = static_cast<double>(hi - lo + 1);
    const int value = lo + static_cast<int>(std::floor(Uniform01() * span));
    return value > hi ? hi : value;
  }
  bool Bernoulli(double probability) { return Uniform01() < probability; }
  // Standard normal by Box-Muller (one of the pair; simple and deterministic).
  double Normal(double mean, double sigma) {
    const double u1 = 1.0 - Uniform01();  // (0, 1]
    const double u2 = Uniform01();
    return mean + sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
};

// SplitMix64 finaliser: a well-mixed 64-bit hash step.
inline std::uint64_t MixBits(std::uint64_t value) {
  value += 0x9E3779B97F4A7C15ull;
  value = (value ^ (value >> 30)) * 0xBF58476D1CE4E5B9ull;
  value = (value ^ (value >> 27)) * 0x94D049BB133111EBull;
  return value ^ (value >> 31);
}

// The seed of one image (or one of its streams), from the dataset seed, the category and the
// image index: images do not depend on each other or on the order they are made in.
inline std::uint64_t DemoImageSeed(std::uint64_t dataset_seed, const std::string& category,
                                   int image_index, std::uint64_t stream) {
  std::uint64_t name_hash = 0xCBF29CE484222325ull;  // FNV-1a
  for (unsigned char c : category) name_hash = (name_hash ^ c) * 0x100000001B3ull;
  std::uint64_t seed = MixBits(dataset_seed);
  seed = MixBits(seed ^ name_hash);
  seed = MixBits(seed ^ static_cast<std::uint64_t>(image_index));
  return MixBits(seed ^ stream);
}

}  // namespace viewaware::internal
