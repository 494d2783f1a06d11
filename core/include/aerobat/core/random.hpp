#pragma once
/// \file random.hpp
/// The one random generator type of the stack: every source of randomness is an `Rng`
/// derived from the run seed, so one seed reproduces a run bit for bit.

#include <cstdint>
#include <random>
#include <string_view>

namespace aerobat::core {

/// Seeded pseudo-random generator (mt19937_64). Distributions are implemented here, not with
/// std:: distributions, whose output differs between standard libraries.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) noexcept : engine_(mix(seed)) {}

  /// An independent stream for a named consumer ("imu", "rrt", ...): same seed and name give
  /// the same stream, regardless of how much other consumers drew.
  [[nodiscard]] static Rng stream(std::uint64_t seed, std::string_view name) noexcept {
    std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
    for (const char c : name) {
      h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
    }
    return Rng(seed ^ mix(h));
  }

  /// Uniform in [0, 1).
  double uniform() noexcept { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box–Muller, one value per call, the pair's second kept).
  double normal() noexcept;
  double normal(double mean, double sigma) noexcept { return mean + sigma * normal(); }
  std::uint64_t next() noexcept { return engine_(); }

 private:
  static std::uint64_t mix(std::uint64_t x) noexcept {  // splitmix64 finaliser
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
  }
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace aerobat::core
