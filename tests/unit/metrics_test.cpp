#include "aquafel/core/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "aquafel/core/fusion.hpp"
#include "test_maps.hpp"

namespace aquafel {
namespace {

/// Hand-made ground-truth zones on 6 water cells: zone 0 = {2, 3} (centre 3), zone 1 = {0, 1, 4}
/// (centre 4), zone 2 = {5} (centre 5).
ActionZones hand_zones() {
  ActionZones z;
  z.radius = 2.0;
  z.centre = {3, 4, 5};
  z.peak = {1.0, 0.5, 0.3};
  z.cells = {{2, 3}, {0, 1, 4}, {5}};
  z.zone_of = {1, 1, 0, 0, 1, 2};
  z.priority = {40, 30, 20};
  return z;
}
const std::vector<double> kTruth{0.1, 0.2, 0.9, 1.0, 0.5, 0.3};
const std::vector<double> kEstimate{0.0, 0.4, 0.7, 0.9, 0.8, 0.3};
// truth - estimate = 0.1, -0.2, 0.2, 0.1, -0.3, 0.0

TEST(Metrics, MeanSquaredErrorOfAHandCase) {
  EXPECT_NEAR(mean_squared_error(kTruth, kEstimate), 0.19 / 6.0, 1e-15);
  EXPECT_EQ(mean_squared_error(kTruth, kTruth), 0.0);
  EXPECT_THROW(mean_squared_error({1.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(mean_squared_error({}, {}), std::invalid_argument);
}

TEST(Metrics, PeakErrorIsTheErrorAtTheGroundTruthZoneCentre) {
  const RunMetrics m = evaluate_run(kTruth, kEstimate, hand_zones());
  ASSERT_EQ(m.peak_error.size(), 3u);
  EXPECT_NEAR(m.peak_error[0], 0.1, 1e-15);  // |1.0 - 0.9| at cell 3
  EXPECT_NEAR(m.peak_error[1], 0.3, 1e-15);  // |0.5 - 0.8| at cell 4
  EXPECT_NEAR(m.peak_error[2], 0.0, 1e-15);
  EXPECT_NEAR(m.mse_lake, 0.19 / 6.0, 1e-15);
}

TEST(Metrics, AlignedZoneMseComparesTheSameCells) {
  const RunMetrics m = evaluate_run(kTruth, kEstimate, hand_zones());
  ASSERT_EQ(m.mse_zones.size(), 3u);
  EXPECT_NEAR(m.mse_zones[0], (0.04 + 0.01) / 2.0, 1e-15);
  EXPECT_NEAR(m.mse_zones[1], (0.01 + 0.04 + 0.09) / 3.0, 1e-15);
  EXPECT_NEAR(m.mse_zones[2], 0.0, 1e-15);
}

TEST(Metrics, PaperIndexZoneMseShiftsTruthByEarlierZoneCells) {
  const RunMetrics m = evaluate_run(kTruth, kEstimate, hand_zones());
  ASSERT_EQ(m.mse_zones_paper_index.size(), 3u);
  // Zone 0: no earlier zone, identical to the aligned value.
  EXPECT_DOUBLE_EQ(m.mse_zones_paper_index[0], m.mse_zones[0]);
  // Zone 1, cells 0, 1, 4; earlier cells {2, 3}: shifts 0, 0, 2 -> truth[0], truth[1], truth[2]
  // against estimate[0], estimate[1], estimate[4]: 0.1^2, 0.2^2, (0.9 - 0.8)^2.
  EXPECT_NEAR(m.mse_zones_paper_index[1], (0.01 + 0.04 + 0.01) / 3.0, 1e-15);
  // Zone 2, cell 5; earlier cells {0..4}: shift 5 -> (truth[0] - estimate[5])^2 = 0.2^2.
  EXPECT_NEAR(m.mse_zones_paper_index[2], 0.04, 1e-15);
  EXPECT_GT(std::abs(m.mse_zones_paper_index[1] - m.mse_zones[1]), 0.02);
}

TEST(Metrics, ZoneMetricsOnComputedZones) {
  const LakeMap map = test::rectangle_map(20, 10);
  const auto truth = test::field_on_water(map, [](Cell c) { return test::bump(c, {5, 5}, 1.0, 1.5); });
  auto est = truth;
  for (double& v : est) v += 0.1;
  const ActionZones z = compute_action_zones(map, truth, 2, 3.0, 0.33);
  ASSERT_EQ(z.size(), 1);
  const RunMetrics m = evaluate_run(truth, est, z);
  EXPECT_NEAR(m.mse_lake, 0.01, 1e-15);
  EXPECT_NEAR(m.peak_error[0], 0.1, 1e-15);
  EXPECT_NEAR(m.mse_zones[0], 0.01, 1e-15);
}

ZoneModel zone_model(int zone, std::vector<int> cells, std::vector<double> mean,
                     std::vector<double> sd) {
  ZoneModel z;
  z.zone = zone;
  z.cells = std::move(cells);
  z.mean = std::move(mean);
  z.stddev = std::move(sd);
  return z;
}

TEST(Fusion, ReplacePutsZoneValuesOnZoneCellsOnly) {
  std::vector<double> mean{0, 1, 2, 3, 4, 5}, sd{1, 1, 1, 1, 1, 1};
  fuse_models(FusionMode::kReplace,
              {zone_model(0, {1, 3}, {10, 30}, {0.1, 0.3}), zone_model(1, {5}, {50}, {0.5})}, mean,
              sd);
  EXPECT_EQ(mean, (std::vector<double>{0, 10, 2, 30, 4, 50}));
  EXPECT_EQ(sd, (std::vector<double>{1, 0.1, 1, 0.3, 1, 0.5}));
}

TEST(Fusion, BcmWithZoneModelsEqualToThePriorLeavesTheMapUnchanged) {
  const std::vector<double> m0{0.1, -0.4, 0.9, 0.3, 0.0}, s0{0.5, 1.0, 0.05, 0.2, 0.7};
  const std::vector<int> all{0, 1, 2, 3, 4};
  for (FusionMode mode : {FusionMode::kBcm, FusionMode::kRobustBcm}) {
    std::vector<double> mean = m0, sd = s0;
    fuse_models(mode, {zone_model(0, all, m0, s0), zone_model(1, all, m0, s0)}, mean, sd);
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(mean[i], m0[i], 1e-12) << to_string(mode) << " cell " << i;
      EXPECT_NEAR(sd[i], s0[i], 1e-12) << to_string(mode) << " cell " << i;
    }
  }
}

TEST(Fusion, BcmOfConfidentZoneModelsMovesTheMeanAndShrinksTheStd) {
  std::vector<double> mean{0.2, 0.7}, sd{0.5, 0.3};
  // Cell 0: prior (0.2, 0.5), zones (0.6, 0.2) and (0.4, 0.25): precision 4 + 21 + 12 = 37,
  // precision-weighted mean 0.8 + 14.2 + 5.6 = 20.6. Cell 1 is in no zone.
  fuse_models(FusionMode::kBcm,
              {zone_model(0, {0}, {0.6}, {0.2}), zone_model(1, {0}, {0.4}, {0.25})}, mean, sd);
  EXPECT_NEAR(mean[0], 20.6 / 37.0, 1e-12);
  EXPECT_NEAR(sd[0], 1.0 / std::sqrt(37.0), 1e-12);
  EXPECT_LT(sd[0], 0.2);
  EXPECT_GT(mean[0], 0.4);
  EXPECT_NEAR(mean[1], 0.7, 1e-12);
  EXPECT_NEAR(sd[1], 0.3, 1e-12);
  // One confident expert against a vague prior: the expert wins.
  std::vector<double> m1{0.0}, s1{1.0};
  fuse_models(FusionMode::kBcm, {zone_model(0, {0}, {1.0}, {0.1})}, m1, s1);
  EXPECT_NEAR(m1[0], 1.0, 1e-12);
  EXPECT_NEAR(s1[0], 0.1, 1e-12);
}

TEST(Fusion, RobustBcmWeightsByEntropyReduction) {
  std::vector<double> mean{0.0, 0.5}, sd{1.0, 0.2};
  // Cell 0: s_k^2 = 0.5 s0^2 -> b = 0.5 ln 2. Cell 1: the zone is vaguer than the prior -> b = 0.
  fuse_models(FusionMode::kRobustBcm,
              {zone_model(0, {0, 1}, {1.0, 0.9}, {std::sqrt(0.5), 0.4})}, mean, sd);
  const double b = 0.5 * std::log(2.0);
  const double prec = 1.0 + b * (2.0 - 1.0), eta = b * (1.0 / 0.5);
  EXPECT_NEAR(mean[0], eta / prec, 1e-12);
  EXPECT_NEAR(sd[0], 1.0 / std::sqrt(prec), 1e-12);
  EXPECT_NEAR(mean[1], 0.5, 1e-12);
  EXPECT_NEAR(sd[1], 0.2, 1e-12);
}

TEST(Fusion, BcmWithZoneModelsVaguerThanThePriorStaysBounded) {
  std::vector<double> mean{0.5}, sd{0.1};
  fuse_models(FusionMode::kBcm, {zone_model(0, {0}, {0.4}, {0.5}), zone_model(1, {0}, {0.6}, {0.5})},
              mean, sd);
  EXPECT_GE(mean[0], 0.4);
  EXPECT_LE(mean[0], 0.6);
  EXPECT_LE(sd[0], 0.5);
}

TEST(Fusion, InconsistentSizesAreRejected) {
  std::vector<double> mean{0, 1}, sd{1};
  EXPECT_THROW(fuse_models(FusionMode::kBcm, {}, mean, sd), std::invalid_argument);
  std::vector<double> m2{0, 1}, s2{1, 1};
  EXPECT_THROW(fuse_models(FusionMode::kReplace, {zone_model(0, {0, 1}, {1.0}, {1.0, 1.0})}, m2, s2),
               std::invalid_argument);
}

TEST(Fusion, ModeNamesRoundTrip) {
  for (FusionMode m : {FusionMode::kReplace, FusionMode::kBcm, FusionMode::kRobustBcm}) {
    FusionMode out = FusionMode::kReplace;
    ASSERT_TRUE(parse_fusion_mode(to_string(m), &out)) << to_string(m);
    EXPECT_EQ(out, m);
  }
  FusionMode out = FusionMode::kBcm;
  EXPECT_FALSE(parse_fusion_mode("average", &out));
  EXPECT_EQ(out, FusionMode::kBcm);
}

}  // namespace
}  // namespace aquafel
