#include "aquafel/core/random.hpp"

namespace aquafel {

PyRandom::PyRandom(std::uint64_t seed) {
  // init_genrand(19650218), then init_by_array(key) as in the MT19937 reference code; the key
  // (at most 2 words) is shorter than the state, so the first pass runs kN times.
  mt_[0] = 19650218u;
  for (int i = 1; i < kN; ++i)
    mt_[i] = 1812433253u * (mt_[i - 1] ^ (mt_[i - 1] >> 30)) + std::uint32_t(i);
  const std::uint32_t key[2] = {std::uint32_t(seed & 0xffffffffu), std::uint32_t(seed >> 32)};
  const int key_length = key[1] != 0 ? 2 : 1;
  int i = 1;
  auto advance = [&] {
    if (++i >= kN) {
      mt_[0] = mt_[kN - 1];
      i = 1;
    }
  };
  for (int k = 0; k < kN; ++k) {
    const int j = k % key_length;
    mt_[i] = (mt_[i] ^ ((mt_[i - 1] ^ (mt_[i - 1] >> 30)) * 1664525u)) + key[j] + std::uint32_t(j);
    advance();
  }
  for (int k = kN - 1; k > 0; --k) {
    mt_[i] = (mt_[i] ^ ((mt_[i - 1] ^ (mt_[i - 1] >> 30)) * 1566083941u)) - std::uint32_t(i);
    advance();
  }
  mt_[0] = 0x80000000u;
}

void PyRandom::twist() {
  constexpr std::uint32_t kUpper = 0x80000000u, kLower = 0x7fffffffu, kMatrix = 0x9908b0dfu;
  for (int i = 0; i < kN; ++i) {
    const std::uint32_t y = (mt_[i] & kUpper) | (mt_[(i + 1) % kN] & kLower);
    mt_[i] = mt_[(i + 397) % kN] ^ (y >> 1) ^ ((y & 1u) ? kMatrix : 0u);
  }
  index_ = 0;
}

std::uint32_t PyRandom::next_u32() {
  if (index_ >= kN) twist();
  std::uint32_t y = mt_[index_++];
  y ^= y >> 11;
  y ^= (y << 7) & 0x9d2c5680u;
  y ^= (y << 15) & 0xefc60000u;
  y ^= y >> 18;
  return y;
}

double PyRandom::random() {
  const std::uint32_t a = next_u32() >> 5, b = next_u32() >> 6;
  return (a * 67108864.0 + b) * kTwoToMinus53;  // a * 2^26 + b: 53 bits
}

VehicleRandom::VehicleRandom(std::uint64_t seed, int vehicle, StreamConfig config)
    : config_(config), vehicle_(vehicle), own_(seed), fleet_(config.fleet_stream ? seed : 0) {
  if (!config_.fleet_stream) return;
  // The stream starts with the initial velocities, 2 draws per vehicle, vehicle by vehicle.
  fleet_.discard_random(2u * std::uint64_t(vehicle_));
  pending_skip_ = 2u * std::uint64_t(config_.fleet_size - 1 - vehicle_);
}

double VehicleRandom::uniform(double hi) {
  if (config_.fleet_stream) return fleet_.uniform(0.0, hi);
  return hi * unit_from_u64(own_());
}

void VehicleRandom::begin_update() {
  if (!config_.fleet_stream) return;
  fleet_.discard_random(pending_skip_ + 8u * std::uint64_t(vehicle_));
  pending_skip_ = 8u * std::uint64_t(config_.fleet_size - 1 - vehicle_);
}

}  // namespace aquafel
