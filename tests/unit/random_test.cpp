#include <gtest/gtest.h>

#include <vector>

#include "aquafel/core/random.hpp"

namespace aquafel {
namespace {

// Expected values printed by CPython 3.11: `random.seed(s); random.random()` etc.
TEST(PyRandom, MatchesCPythonRandom) {
  PyRandom a(1000004);
  EXPECT_EQ(a.next_u32(), 2136786007u);  // random.seed(1000004); random.getrandbits(32)
  PyRandom b(1000004);
  EXPECT_DOUBLE_EQ(b.random(), 0.4975092572036143);
  EXPECT_DOUBLE_EQ(b.uniform(0.0, 3.0), 0.4638162632909778);
  PyRandom zero(0);
  EXPECT_DOUBLE_EQ(zero.random(), 0.8444218515250481);
  PyRandom wide(5000000000ull);  // two 32-bit key words
  EXPECT_DOUBLE_EQ(wide.random(), 0.08666010167354754);
}

TEST(PyRandom, MatchesCPythonAcrossTheStateTwist) {
  PyRandom r(1000001);
  EXPECT_DOUBLE_EQ(r.uniform(0, 3), 0.5499195757170304);
  EXPECT_DOUBLE_EQ(r.uniform(0, 3), 1.7465230156066767);
  EXPECT_DOUBLE_EQ(r.uniform(0, 3), 2.777953168522993);
  r.discard_random(696);                         // draws 4..699: 1400 words, past 624 twice
  EXPECT_DOUBLE_EQ(r.random(), 0.6124902941777511);  // the 700th random()
}

/// Three vehicles replaying the fleet stream see exactly the one-process interleaving: initial
/// velocities vehicle by vehicle, then 8 draws per vehicle per update in vehicle order.
TEST(VehicleRandom, FleetStreamReplaysTheInterleavedSequence) {
  const int fleet = 3;
  PyRandom one(77);
  std::vector<std::vector<double>> expected(fleet);
  for (int k = 0; k < fleet; ++k)
    for (int d = 0; d < 2; ++d) expected[k].push_back(one.uniform(0, 3.0));
  for (int it = 0; it < 5; ++it)
    for (int k = 0; k < fleet; ++k)
      for (int d = 0; d < 8; ++d) expected[k].push_back(one.uniform(0, 2.0));
  for (int k = 0; k < fleet; ++k) {
    VehicleRandom r(77, k, StreamConfig{true, fleet});
    std::vector<double> got;
    for (int d = 0; d < 2; ++d) got.push_back(r.uniform(3.0));
    for (int it = 0; it < 5; ++it) {
      r.begin_update();
      for (int d = 0; d < 8; ++d) got.push_back(r.uniform(2.0));
    }
    EXPECT_EQ(got, expected[k]) << "vehicle " << k;
  }
}

TEST(VehicleRandom, OwnStreamsDifferBetweenSeeds) {
  VehicleRandom a(1, 0, StreamConfig{}), b(2, 0, StreamConfig{});
  EXPECT_NE(a.uniform(1.0), b.uniform(1.0));
}

}  // namespace
}  // namespace aquafel
