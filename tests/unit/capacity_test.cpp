#include "aquafel/core/capacity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "aquafel/core/mission.hpp"

namespace aquafel {
namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(DenseGpCapacity, ProjectMissionsFit) {
  // The largest documented runs: 8 ASVs, paper profile (lambda 0.3), 20 km; the 30 km sweep.
  MissionConfig paper8 = make_mission(Planner::kAquafelFederated, Profile::kPaper, 8, 100);
  paper8.total_distance = 200;
  EXPECT_EQ(dense_gp_capacity_problem(9000, paper8), "");
  MissionConfig sweep = make_mission(Planner::kAquafelFederated, Profile::kPaper, 4, 100);
  sweep.total_distance = 300;
  EXPECT_EQ(dense_gp_capacity_problem(9000, sweep), "");
  EXPECT_EQ(dense_gp_capacity_problem(kDenseGpMaxWaterCells, MissionConfig()), "");
  EXPECT_NEAR(expected_samples(paper8), 8 * (200 / 3.0 + 1), 1e-9);
}

TEST(DenseGpCapacity, TooManyWaterCellsNamesTheLimitAndTheSparseBackend) {
  const MissionConfig m;
  const std::string e = dense_gp_capacity_problem(1000000, m);
  EXPECT_TRUE(contains(e, "1000000 water cells")) << e;
  EXPECT_TRUE(contains(e, "at most " + std::to_string(kDenseGpMaxWaterCells) + " water cells"))
      << e;
  EXPECT_TRUE(contains(e, "sparse backend `gmrf`")) << e;
  EXPECT_EQ(dense_gp_capacity_problem(kDenseGpMaxWaterCells + 1, m).empty(), false);
  MissionConfig sparse;  // the GMRF backend is not refused
  sparse.gp.backend = GpBackend::kGmrf;
  EXPECT_TRUE(dense_gp_capacity_problem(1000000, sparse).empty());
}

TEST(DenseGpCapacity, TooManySamplesNamesTheLimit) {
  MissionConfig m;
  m.total_distance = 1e4;  // 1000 km at 100 m cells
  const std::string e = dense_gp_capacity_problem(9000, m);
  EXPECT_TRUE(contains(e, "10671 samples")) << e;
  EXPECT_TRUE(contains(e, "gmrf")) << e;
  m.total_distance = HUGE_VAL;
  EXPECT_FALSE(dense_gp_capacity_problem(9000, m).empty());
}

TEST(MissionValidate, RefusesNonFiniteAndAbsurdValues) {
  for (double d : {HUGE_VAL, std::nan(""), 4294967296.0 * 10, 0.0}) {
    MissionConfig m;
    m.total_distance = d;
    m.exploration_distance = 1;
    bool named = false;
    for (const auto& p : m.validate()) named |= contains(p, "total_distance");
    EXPECT_TRUE(named) << d;
  }
  MissionConfig m;
  m.lambda = HUGE_VAL;
  m.vmax = HUGE_VAL;
  EXPECT_EQ(m.validate().size(), 2u);
  EXPECT_TRUE(MissionConfig().validate().empty());
}

}  // namespace
}  // namespace aquafel
