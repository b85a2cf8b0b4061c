// The server and zone-node roles refuse bad samples with a reason and count them, and keep
// everything they had accepted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "aquafel/core/server.hpp"
#include "aquafel/core/watchdog.hpp"
#include "aquafel/core/zone_node.hpp"
#include "test_maps.hpp"

namespace aquafel {
namespace {
using test::sample;
using test::square_lake;

MissionConfig four_vehicles() {
  MissionConfig m = make_mission(Planner::kAquafelFederated, Profile::kReference, 4, 20.0);
  m.total_distance = 40;
  m.exploration_distance = 20;
  return m;
}

TEST(ServerRole, RefusesAndCountsBadSamplesKeepingAcceptedData) {
  const LakeMap map = square_lake();
  MissionServer server(map, four_vehicles());
  ASSERT_TRUE(server.on_sample(sample(0, 10.5, 10.5, 0.4)));
  EXPECT_FALSE(server.on_sample(sample(1, 10.5, 11.5, std::numeric_limits<double>::quiet_NaN())));
  EXPECT_NE(server.last_rejection().find("non-finite"), std::string::npos);
  EXPECT_FALSE(server.on_sample(sample(2, 0.5, 0.5, 0.2)));  // land
  EXPECT_NE(server.last_rejection().find("off the lake"), std::string::npos);
  EXPECT_FALSE(server.on_sample(sample(9, 10.5, 12.5, 0.2)));  // not in the fleet
  EXPECT_NE(server.last_rejection().find("unknown vehicle 9"), std::string::npos);
  EXPECT_FALSE(server.on_sample(sample(0, std::numeric_limits<double>::infinity(), 3, 0.2)));
  EXPECT_EQ(server.rejected_samples(), 4);
  EXPECT_EQ(server.central().num_samples(), 1);  // the accepted one is still there
  EXPECT_EQ(server.central_samples().size(), 1u);
}

TEST(ZoneNodeRole, RefusesSamplesOfOtherZonesAndBeforeThePlan) {
  const LakeMap map = square_lake();
  const MissionConfig m = four_vehicles();
  ZoneNode node(map, m, 0);
  EXPECT_FALSE(node.on_sample(sample(0, 10.5, 10.5, 0.3)));  // no plan yet
  EXPECT_TRUE(node.on_exploration_sample(sample(1, 12.5, 10.5, 0.3)));
  EXPECT_FALSE(node.on_exploration_sample(sample(1, 1.5, 1.5, 0.3)));  // land
  ZonePlan plan;
  std::vector<double> field(map.num_water(), 0.0);
  field[map.water_index({10, 10})] = 1.0;
  plan.zones = compute_action_zones(map, field, 4, 5.0, 0.33);
  plan.assignment = {0, 0, -1, -1};
  node.on_plan(plan);
  EXPECT_EQ(node.num_samples(), 1);
  EXPECT_TRUE(node.on_sample(sample(0, 10.5, 10.5, 0.9)));
  EXPECT_FALSE(node.on_sample(sample(3, 10.5, 11.5, 0.9)));  // vehicle 3 is not in zone 0
  EXPECT_NE(node.last_rejection().find("not in zone 0"), std::string::npos);
  EXPECT_EQ(node.rejected_samples(), 3);
  EXPECT_EQ(node.num_samples(), 2);
}

TEST(ServerRole, InvalidMissionIsRefusedNamingEveryProblem) {
  const LakeMap map = square_lake();
  MissionConfig m = four_vehicles();
  m.lambda = -1;
  m.vehicles = 0;
  try {
    MissionServer s(map, m);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lambda"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("vehicles"), std::string::npos);
  }
}

}  // namespace
}  // namespace aquafel

namespace aquafel {
namespace {
TEST(GuidanceWatchdog, TripsWhenGuidanceIsOlderThanTheTimeoutAndRecovers) {
  GuidanceWatchdog w(30.0);
  EXPECT_EQ(w.update(100.0), GuidanceWatchdog::State::kWaiting);  // nothing heard yet
  w.on_guidance(100.0);
  EXPECT_EQ(w.update(129.0), GuidanceWatchdog::State::kNormal);
  EXPECT_EQ(w.update(131.0), GuidanceWatchdog::State::kHolding);
  EXPECT_EQ(w.trips(), 1);
  EXPECT_EQ(w.update(500.0), GuidanceWatchdog::State::kHolding);
  EXPECT_EQ(w.trips(), 1);
  w.on_guidance(501.0);
  EXPECT_EQ(w.update(502.0), GuidanceWatchdog::State::kNormal);
  EXPECT_EQ(w.recoveries(), 1);
}
}  // namespace
}  // namespace aquafel
