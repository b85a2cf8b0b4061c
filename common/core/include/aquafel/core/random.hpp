#pragma once
/// Random streams of the vehicles' swarm updates.
#include <array>
#include <cstdint>
#include <random>

namespace aquafel {

/// The generator of Python's `random` module: MT19937 seeded like `random.seed(n)` for a
/// non-negative integer n (init_by_array over n's 32-bit words, least significant first), with
/// `random()` built from two 32-bit outputs (53 bits). The authors' code draws every PSO
/// coefficient from this one stream, seeded with the ground truth's seed (REFERENCE §3, §5), so
/// the reference profile can replay their exact draws.
/// 2^-53: a 53-bit integer times this is a double uniform in [0, 1) (CPython's random() and the
/// top 53 bits of a 64-bit draw).
constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;
/// A double uniform in [0, 1) from the top 53 bits of a 64-bit draw (std::mt19937_64).
inline double unit_from_u64(std::uint64_t draw) { return double(draw >> 11) * kTwoToMinus53; }

class PyRandom {
 public:
  explicit PyRandom(std::uint64_t seed);
  std::uint32_t next_u32();
  /// random.random(): uniform in [0, 1).
  double random();
  /// random.uniform(a, b) = a + (b - a) * random().
  double uniform(double a, double b) { return a + (b - a) * random(); }
  /// Skips `n` random() draws.
  void discard_random(std::uint64_t n) {
    for (std::uint64_t i = 0; i < 2 * n; ++i) next_u32();
  }

 private:
  static constexpr int kN = 624;
  void twist();
  std::array<std::uint32_t, kN> mt_{};
  int index_ = kN;
};

/// Where a vehicle's uniform draws come from.
struct StreamConfig {
  /// false: the vehicle's own stream (std::mt19937_64), independent of the other vehicles.
  /// true: the authors' single fleet stream (PyRandom seeded with the mission seed): the initial
  /// velocities are drawn vehicle by vehicle (x, y), then every iteration every vehicle draws its
  /// 8 coefficients in vehicle order; each vehicle replays the stream and skips the other
  /// vehicles' draws, so separate vehicle processes reproduce the one-process sequence.
  bool fleet_stream = false;
  int fleet_size = 1;
};

class VehicleRandom {
 public:
  VehicleRandom(std::uint64_t seed, int vehicle, StreamConfig config);
  /// Uniform in [0, hi): the next of this vehicle's draws.
  double uniform(double hi);
  /// Marks the start of one swarm update (8 draws in the fleet stream): skips the draws of the
  /// vehicles before this one; the vehicles after it are skipped at the next update.
  void begin_update();

 private:
  StreamConfig config_;
  int vehicle_;
  std::mt19937_64 own_;
  PyRandom fleet_;
  std::uint64_t pending_skip_ = 0;  ///< draws of the vehicles after this one, not yet skipped
};

}  // namespace aquafel
