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

// The reference profile's stuck-leader rule ends a check interval when the leading vehicle did
// not move and switches (or finishes) when it did not move over the interval. A vehicle the
// server declared lost stops too; the rule follows the live fleet (set_lost), or a mission
// switched as soon as a leader far ahead was lost.
TEST(MissionServerRule, ALostLeaderIsNotAStuckLeader) {
  const LakeMap map = square_lake();
  const MissionConfig m = four_vehicles();  // reference: stuck_leader_stop; exploration 20 cells
  ASSERT_TRUE(m.stuck_leader_stop);
  auto others_at_switch = [&](bool told) {
    MissionServer server(map, m);
    auto states = [](double leader, double rest) {
      std::vector<VehicleState> s(4);
      for (int v = 0; v < 4; ++v) {
        s[v].vehicle = v;
        s[v].position = {10.5 + v, 10.5};
        s[v].distance = v == 0 ? leader : rest;
      }
      return s;
    };
    Step step = server.start(states(0, 0));
    double rest = 0.0;
    for (int i = 1; i < 200; ++i) {
      while (step == Step::kSample) {
        for (int v : server.sampling_vehicles()) server.on_sample(sample(v, 10.5 + v, 10.5 + (i % 5), 0.5));
        step = server.after_sampling();
      }
      if (step == Step::kSwitch || step == Step::kFinish) return rest;
      rest = 0.5 * i;  // the others move on; vehicle 0 went 12 cells at once, then was lost
      step = server.after_move(states(12.0, rest));
      if (told && i == 1) server.set_lost({0});
    }
    return rest;
  };
  EXPECT_LT(others_at_switch(false), 3.0);   // without the rule: switched two moves after the loss
  EXPECT_GE(others_at_switch(true), 20.0);   // the rest of the fleet goes on to the exploration distance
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
