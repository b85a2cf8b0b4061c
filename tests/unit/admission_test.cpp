// Admission in the core: identity binding (check_origin, run_role), sample plausibility (range,
// speed) and the refusals counted by reason. No sockets.
#include <gtest/gtest.h>

#include <deque>

#include "aquafel/core/admission.hpp"
#include "aquafel/core/bus.hpp"
#include "aquafel/core/server.hpp"
#include "aquafel/core/simulator.hpp"
#include "aquafel/core/zone_node.hpp"
#include "test_maps.hpp"

namespace aquafel {
namespace {
using test::square_lake;

Origin known(RoleKind r, int id) { return Origin{Origin::Kind::kKnown, Address{r, id}}; }

Sample sample(int vehicle, double x, double y, double value, std::int64_t tick = 0, std::uint32_t boot = 1) {
  Sample s;
  s.vehicle = vehicle;
  s.boot = boot;
  s.tick = tick;
  s.position = {x, y};
  s.value = value;
  return s;
}

TEST(Admission, AVehicleSpeaksOnlyForItself) {
  const Message own = SampleMsg{-1, sample(2, 1, 1, 0.5)};
  const Message forged = SampleMsg{-1, sample(0, 1, 1, 0.5)};
  EXPECT_EQ(check_origin(own, known(RoleKind::kVehicle, 2)), "");
  EXPECT_EQ(check_origin(forged, known(RoleKind::kVehicle, 2)), reason::kIdentityMismatch);
  VehicleState st;
  st.vehicle = 0;
  EXPECT_EQ(check_origin(st, known(RoleKind::kVehicle, 2)), reason::kIdentityMismatch);
  EXPECT_EQ(check_origin(Hello{{RoleKind::kVehicle, 0}, 1}, known(RoleKind::kVehicle, 2)), reason::kIdentityMismatch);
  EXPECT_EQ(check_origin(Hello{{RoleKind::kVehicle, 2}, 1}, known(RoleKind::kVehicle, 2)), "");
  // A vehicle cannot command, welcome, plan or guide.
  EXPECT_EQ(check_origin(Command{}, known(RoleKind::kVehicle, 2)), reason::kIdentityMismatch);
  EXPECT_EQ(check_origin(PlanMsg{}, known(RoleKind::kVehicle, 2)), reason::kIdentityMismatch);
  GuidanceMsg g;
  g.guidance.swarm = 2;
  EXPECT_EQ(check_origin(g, known(RoleKind::kVehicle, 2)), reason::kIdentityMismatch);
}

TEST(Admission, ZoneNodeSpeaksForItsZoneAndTheServerForAll) {
  GuidanceMsg g;
  g.guidance.swarm = 1;
  EXPECT_EQ(check_origin(g, known(RoleKind::kNode, 1)), "");
  EXPECT_EQ(check_origin(g, known(RoleKind::kNode, 3)), reason::kIdentityMismatch);
  EXPECT_EQ(check_origin(g, known(RoleKind::kServer, 0)), "");  // a zone the server took over
  g.guidance.swarm = -1;
  EXPECT_EQ(check_origin(g, known(RoleKind::kNode, 1)), reason::kIdentityMismatch);  // fleet guidance
  EXPECT_EQ(check_origin(Command{}, known(RoleKind::kNode, 1)), reason::kIdentityMismatch);
  EXPECT_EQ(check_origin(Command{}, known(RoleKind::kServer, 0)), "");
  FitReportMsg r;
  r.report.learner = 3;
  EXPECT_EQ(check_origin(r, known(RoleKind::kNode, 1)), reason::kIdentityMismatch);
  EXPECT_EQ(check_origin(SampleAck{1, 0, 1, {}}, known(RoleKind::kNode, 1)), "");
  EXPECT_EQ(check_origin(SampleAck{-1, 0, 1, {}}, known(RoleKind::kNode, 1)), reason::kIdentityMismatch);
}

TEST(Admission, UncheckedPassesUnknownIsRefused) {
  const Message forged = SampleMsg{-1, sample(0, 1, 1, 0.5)};
  EXPECT_EQ(check_origin(forged, Origin{}), "");
  EXPECT_EQ(check_origin(forged, Origin{Origin::Kind::kUnknown, {}}), reason::kUnknownWriter);
}

TEST(Admission, ScreenRefusesOutOfRangeAndTooFast) {
  PlausibilityConfig c;
  c.has_range = true;
  c.range_lo = 0.0;
  c.range_hi = 1.0;
  c.max_step_cells = 3.0;
  c.slack_cells = 1.0;
  SampleScreen screen(c);
  EXPECT_EQ(screen.check(sample(0, 10, 10, 1000.0)).first, reason::kOutOfRange);
  EXPECT_EQ(screen.check(sample(0, 10, 10, -0.1)).first, reason::kOutOfRange);
  const Sample first = sample(0, 10, 10, 0.5, 4);
  ASSERT_EQ(screen.check(first).first, "");
  screen.accept(first);
  EXPECT_EQ(screen.check(sample(0, 16, 10, 0.5, 6)).first, "");             // 6 cells in 2 ticks: 3 per tick
  EXPECT_EQ(screen.check(sample(0, 18, 10, 0.5, 6)).first, reason::kTooFast);  // 8 > 2 * 3 + 1
  EXPECT_EQ(screen.check(sample(0, 50, 10, 0.5, 4)).first, reason::kTooFast);  // a jump in no time
  EXPECT_EQ(screen.check(sample(0, 50, 10, 0.5, 4, 2)).first, "");  // a new boot has no reference
  EXPECT_EQ(screen.check(sample(1, 50, 10, 0.5, 4)).first, "");     // another vehicle neither
  // Real time: a vehicle starved of CPU travels several steps between two ticks; the mission
  // clock (the cells a boat travels) bounds the jump instead. first.clock is 0.
  Sample starved = sample(0, 18, 10, 0.5, 5);
  EXPECT_EQ(screen.check(starved).first, reason::kTooFast);  // 8 cells in 1 tick
  starved.clock = 8.5;
  EXPECT_EQ(screen.check(starved).first, "");  // 8 cells in 8.5 cells travelled
  starved.position = {30, 10};                 // 20 cells in 8.5 travelled: a position fault
  EXPECT_EQ(screen.check(starved).first, reason::kTooFast);
}

TEST(Admission, ServerAndZoneNodeCountRefusalsByReason) {
  const LakeMap map = square_lake();
  MissionConfig m = make_mission(Planner::kAquafelFederated, Profile::kReference, 4, 20.0);
  m.total_distance = 40;
  m.exploration_distance = 20;
  m.sensor_range_set = true;
  m.sensor_range_lo = 0.0;
  m.sensor_range_hi = 1.0;
  MissionServer server(map, m);
  EXPECT_TRUE(server.on_sample(sample(0, 10.5, 10.5, 0.4, 1)));
  EXPECT_FALSE(server.on_sample(sample(1, 10.5, 10.5, 1000.0, 1)));  // the replayed reading of the attack
  EXPECT_FALSE(server.on_sample(sample(0, 25.5, 15.5, 0.4, 1)));     // 15 cells in no time
  EXPECT_FALSE(server.on_sample(sample(9, 10.5, 10.5, 0.4, 1)));
  EXPECT_EQ(server.rejections().at(reason::kOutOfRange), 1);
  EXPECT_EQ(server.rejections().at(reason::kTooFast), 1);
  EXPECT_EQ(server.rejections().at(reason::kUnknownVehicle), 1);
  EXPECT_EQ(server.central().num_samples(), 1);

  ZoneNode node(map, m, 0);
  EXPECT_FALSE(node.on_exploration_sample(sample(1, 12.5, 10.5, 7.0)));
  EXPECT_EQ(node.rejections().at(reason::kOutOfRange), 1);
}

// A port that delivers a script of (message, origin) and then nothing.
struct ScriptPort : Port {
  std::deque<std::pair<Message, Origin>> script;
  double t = 0;
  double now() override { return t += 0.01; }
  void publish(const Message&) override {}
  bool receive(double, Message& out) override {
    Origin o;
    return receive(0, out, o);
  }
  bool receive(double, Message& out, Origin& origin) override {
    if (script.empty()) return false;
    out = script.front().first;
    origin = script.front().second;
    script.pop_front();
    return true;
  }
};

struct CountingRole : Role {
  int heard = 0, polls = 0;
  Address address() const override { return {RoleKind::kServer, 0}; }
  void start(double, Outbox&) override {}
  void on_message(const Message&, double, Outbox&) override { ++heard; }
  void on_time(double, Outbox&) override { ++polls; }
  double wake_at() const override { return 0; }
  bool finished() const override { return polls >= 10; }
  void stop(double, Outbox&) override {}
};

TEST(Admission, RunRoleKeepsForgedMessagesFromTheRoleAndCountsThem) {
  ScriptPort port;
  port.script.push_back({SampleMsg{-1, sample(2, 1, 1, 0.5)}, known(RoleKind::kVehicle, 2)});
  port.script.push_back({SampleMsg{-1, sample(0, 1, 1, 0.5)}, known(RoleKind::kVehicle, 2)});
  port.script.push_back({Command{}, known(RoleKind::kVehicle, 2)});
  port.script.push_back({SampleMsg{-1, sample(0, 1, 1, 0.5)}, Origin{Origin::Kind::kUnknown, {}}});
  CountingRole role;
  EXPECT_EQ(run_role(role, port, {}), "");
  EXPECT_EQ(role.heard, 1);
  EXPECT_EQ(role.rejections().at(reason::kIdentityMismatch), 2);
  EXPECT_EQ(role.rejections().at(reason::kUnknownWriter), 1);
}

// A port whose clock stands still (the role's timer is long due) with a backlog queued, as after
// a step that blocked the role for seconds.
struct BacklogPort : ScriptPort {
  double now() override { return 10.0; }
};

struct FirstPollRole : CountingRole {
  int heard_at_first_poll = -1;
  void on_time(double now, Outbox& out) override {
    if (heard_at_first_poll < 0) heard_at_first_poll = heard;
    CountingRole::on_time(now, out);
  }
};

// The whole backlog reaches the role before its timers run: leases checked after a long step
// would otherwise find every peer whose heartbeat is still queued silent.
TEST(Admission, RunRoleHandsTheRoleItsBacklogBeforeItsTimers) {
  BacklogPort port;
  for (int i = 0; i < 200; ++i)
    port.script.push_back({Heartbeat{{RoleKind::kVehicle, i % 4}, 1}, known(RoleKind::kVehicle, i % 4)});
  FirstPollRole role;
  EXPECT_EQ(run_role(role, port, {}), "");
  EXPECT_EQ(role.heard_at_first_poll, 200);
}

TEST(Admission, CleanMissionsRefuseNothingWithTheSpeedCheck) {
  const LakeMap map = test::ellipse_map(60, 90);
  const GroundTruth truth = shekel_truth(map, {{18.0, 25.0, 40.0}, {42.0, 66.0, 90.0}});
  for (Planner p : {Planner::kAquafelFederated, Planner::kAquafelCentralized, Planner::kLawnmower,
                    Planner::kClassicPso}) {
    MissionConfig c = make_mission(p, Profile::kImproved, 4, 60.0);
    c.total_distance = 60;
    c.exploration_distance = 30;
    c.starts = {{20.5, 30.5}, {40.5, 30.5}, {20.5, 60.5}, {40.5, 60.5}};
    c.sensor_range_set = true;
    c.sensor_range_lo = -1.0;
    c.sensor_range_hi = 2.0;
    const RunResult r = simulate(map, truth, c);
    EXPECT_EQ(r.rejected_samples, 0) << to_string(p);
    EXPECT_TRUE(r.rejections.empty()) << to_string(p);
  }
}

}  // namespace
}  // namespace aquafel
