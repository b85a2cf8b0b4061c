// Faults on the in-memory bus: every scenario runs the real roles on virtual time with seeded
// drops, partitions, crashes and restarts, and checks that the mission completes with no
// accepted sample lost. No sockets, no sleeps; the same seed gives the same run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <tuple>

#include "aquafel/core/bus.hpp"
#include "aquafel/core/metrics.hpp"
#include "aquafel/core/node_role.hpp"
#include "aquafel/core/server_role.hpp"
#include "aquafel/core/simulator.hpp"
#include "aquafel/core/vehicle_role.hpp"
#include "test_maps.hpp"

namespace aquafel {
namespace {

struct Lake {
  LakeMap map = test::ellipse_map(60, 90);
  GroundTruth truth = shekel_truth(map, {{18.0, 25.0, 40.0}, {42.0, 66.0, 90.0}});
};
const Lake& lake() {
  static const Lake l;
  return l;
}

MissionConfig mission(Planner planner = Planner::kAquafelFederated) {
  MissionConfig c = make_mission(planner, Profile::kImproved, 4, 60.0);
  c.total_distance = 60;
  c.exploration_distance = 30;
  c.starts = {{20.5, 30.5}, {40.5, 30.5}, {20.5, 60.5}, {40.5, 60.5}};
  c.seed = 7;
  return c;
}

/// One vehicle role on its own (no bus) on the test lake with mission(): the test drives its
/// messages by hand.
struct LoneVehicle {
  MissionConfig m = mission();
  WaterKeeper keeper{lake().map, m.projection};
  TruthSensor sensor{lake().truth};
  std::unique_ptr<VehicleRole> role(int id, Vec2 at, const VehicleRoleConfig& c, Journal* journal = nullptr) {
    auto agent = std::make_unique<VehicleAgent>(id, at, keeper, vehicle_config(m, id), 1, sensor);
    return std::make_unique<VehicleRole>(id, std::move(agent), 4, true, c, nullptr, journal);
  }
  /// Vehicle 0 at (20.5, 30.5), started and welcomed at time 0 by server boot 9.
  std::unique_ptr<VehicleRole> welcomed(const VehicleRoleConfig& c, Outbox& out) {
    auto v = role(0, {20.5, 30.5}, c);
    v->start(0.0, out);
    v->on_message(Welcome{{RoleKind::kVehicle, 0}, 1, 9, 0, false, false, {}, {}}, 0.0, out);
    return v;
  }
  /// The fleet's exploration guidance with every target at `at`.
  Guidance fleet_guidance(Vec2 at) const {
    Guidance g;
    g.swarm = -1;
    g.coeff = m.explore;
    g.gbest = g.max_mean = g.max_uncertainty = at;
    return g;
  }
};

/// One mission on the in-memory bus with faults; what the server and the vehicles report.
struct Outcome {
  RunResult result;
  std::string failure;
  InMemoryBus::Stats stats;
  long taken = 0;            ///< every sample every vehicle instance took
  double mse = 0.0;
  bool finished = false;
  std::vector<std::string> vehicle_failures;  ///< each live vehicle's failure ("" = ended well)
  ZonePlan plan;  ///< the (last) server's zone plan
  std::map<int, int> failsafe_trips;  ///< real time: vehicle -> times its failsafe started holding
  double switch_s = -1.0;             ///< real time: bus time of the first zone plan
};

struct Harness {
  MissionConfig config = mission();
  FaultPlan faults;
  ProtocolConfig protocol;
  std::uint64_t seed = 11;
  /// Crash condition helpers read the live server.
  InMemoryBus* bus = nullptr;
  double now_s = 0.0;  ///< bus time of the last event (observers)
  MissionRoleHooks extra;  ///< role configuration hooks (real time, boots)
  /// Every sample taken: vehicle, sample, the vehicle's mission time (optional).
  std::function<void(int, const Sample&, double)> on_sample;
  /// Every message published (optional; InMemoryBus::on_publish).
  std::function<void(const Address&, const Message&, double)> on_publish;

  double progress() const {  // leading vehicle's distance / budget
    auto* s = bus ? dynamic_cast<ServerRole*>(bus->role({RoleKind::kServer, 0})) : nullptr;
    if (!s) return 0.0;
    const auto& d = s->mission().distances();
    return *std::max_element(d.begin(), d.end()) / config.total_distance;
  }
  void crash_at(Address who, double fraction, double restart_after_s = -1.0) {
    FaultPlan::Crash c;
    c.who = who;
    c.restart_after_s = restart_after_s;
    c.when = [this, fraction]() { return progress() >= fraction; };
    faults.crashes.push_back(c);
  }

  Outcome run() {
    const Lake& l = lake();
    WaterKeeper keeper(l.map, config.projection);
    TruthSensor sensor(l.truth);
    InMemoryBus b(seed, faults);
    bus = &b;
    b.on_publish = on_publish;
    Outcome o;
    ServerRole* server = nullptr;
    MissionRoleHooks hooks = extra;
    hooks.server = [&](ServerRole& s) {
      server = &s;
      if (extra.server) extra.server(s);
      if (std::getenv("AQUAFEL_TEST_LOG")) s.on_log = [](const std::string& line) { std::fprintf(stderr, "server: %s\n", line.c_str()); };
    };
    std::map<std::pair<int, std::uint32_t>, long> taken;  // per vehicle instance
    hooks.vehicle = [&](VehicleRole& v) {
      const int id = v.address().id;
      if (std::getenv("AQUAFEL_TEST_LOG"))
        v.on_log = [id](const std::string& line) { std::fprintf(stderr, "vehicle/%d: %s\n", id, line.c_str()); };
      v.on_failsafe = [&o, id](bool holding, double) { o.failsafe_trips[id] += holding ? 1 : 0; };
      v.on_sample_taken = [this, &taken, id, &v](const Sample& s, double mission_s, bool) {
        (void)v;
        ++taken[{id, s.boot}];
        if (on_sample) on_sample(id, s, mission_s);
      };
    };
    add_mission_roles(b, l.map, config, keeper, sensor, protocol, hooks);
    b.after_event = [this, &b, &o](double now) {
      now_s = now;
      auto* s = o.switch_s < 0 ? dynamic_cast<ServerRole*>(b.role({RoleKind::kServer, 0})) : nullptr;
      if (s && s->mission().phase() != Phase::kExploration) o.switch_s = now;
    };
    o.stats = b.run(3600.0);
    bus = nullptr;
    for (auto& [k, n] : taken) o.taken += n;
    for (int v = 0; v < config.vehicles; ++v)
      if (Role* r = b.role({RoleKind::kVehicle, v})) o.vehicle_failures.push_back(r->failure());
    if (std::getenv("AQUAFEL_TEST_LOG"))
      for (int v = 0; v < config.vehicles; ++v)
        if (auto* r = dynamic_cast<VehicleRole*>(b.role({RoleKind::kVehicle, v})))
          std::fprintf(stderr, "at the end: vehicle/%d distance %.2f done %d finished %d unacked %zu\n", v, r->agent().state().distance,
                       int(r->agent().state().done), int(r->finished()), r->unacknowledged());
    auto* s = dynamic_cast<ServerRole*>(b.role({RoleKind::kServer, 0}));
    o.finished = s && s->finished() && s->failure().empty() && !s->result().mean.empty();
    if (s) {
      o.result = s->result();
      o.failure = s->failure();
      o.plan = s->mission().zone_plan();
      if (o.stats.timed_out) o.failure += " still waiting: " + s->waiting_for();
      if (!o.result.mean.empty()) o.mse = mean_squared_error(l.truth.on_water(l.map), o.result.mean);
    }
    (void)server;
    return o;
  }
};

/// Every sample taken was learned (one fit each) or refused: none lost.
void expect_none_lost(const Outcome& o) { EXPECT_EQ(o.result.fits + o.result.rejected_samples, o.taken); }

Outcome clean_run() {
  Harness h;
  h.faults.delay_s = 0.001;
  return h.run();
}

TEST(Faults, CleanRunOnTheBusEqualsTheSimulator) {
  const Outcome o = clean_run();
  ASSERT_TRUE(o.finished) << o.failure;
  const RunResult sim = simulate(lake().map, lake().truth, mission());
  EXPECT_EQ(o.result.mean, sim.mean);  // latency does not change a lock-step mission
  EXPECT_EQ(o.result.samples, sim.samples);
  expect_none_lost(o);
  EXPECT_EQ(o.result.delivery.duplicates, 0);
  EXPECT_TRUE(o.result.events.empty());
}

TEST(Faults, TwentyPercentLossCompletesWithTheCleanResultAndNoSampleTwice) {
  const Outcome clean = clean_run();
  for (std::uint64_t seed : {1, 2, 3}) {
    Harness h;
    h.seed = seed;
    h.faults.delay_s = 0.001;
    h.faults.jitter_s = 0.002;
    h.faults.drop = 0.2;
    const Outcome o = h.run();
    ASSERT_TRUE(o.finished) << "seed " << seed << ": " << o.failure << " end " << o.stats.end_s << " timed out " << o.stats.timed_out << " tick " << o.result.iterations;
    EXPECT_GT(o.stats.dropped, 0);
    // Repeats and idempotent answers: the lock-step mission learns the same data in the same order.
    EXPECT_EQ(o.result.mean, clean.result.mean) << "seed " << seed;
    EXPECT_EQ(o.result.fits, clean.result.fits);
    EXPECT_EQ(o.taken, clean.taken);  // every sample taken once, and each learned once
    EXPECT_TRUE(o.result.events.empty()) << "a peer was declared lost under 20 % loss";
    expect_none_lost(o);
  }
}

TEST(Faults, SameSeedSameRun) {
  Harness a, b;
  for (Harness* h : {&a, &b}) {
    h->faults.delay_s = 0.001;
    h->faults.jitter_s = 0.003;
    h->faults.drop = 0.3;
  }
  const Outcome x = a.run(), y = b.run();
  ASSERT_TRUE(x.finished && y.finished);
  EXPECT_EQ(x.stats.dropped, y.stats.dropped);
  EXPECT_EQ(x.stats.end_s, y.stats.end_s);
  EXPECT_EQ(x.result.mean, y.result.mean);
}

TEST(Faults, LostVehicleIsDetectedWithinFiveSecondsAndTheMissionCompletesWithoutIt) {
  for (double at : {0.3, 0.7}) {  // in exploration, and in exploitation
    Harness h;
    h.faults.delay_s = 0.001;
    h.crash_at({RoleKind::kVehicle, 2}, at);
    const Outcome o = h.run();
    ASSERT_TRUE(o.finished) << "crash at " << at << ": " << o.failure;
    ASSERT_FALSE(o.result.events.empty());
    const PeerEvent& e = o.result.events.front();
    EXPECT_EQ(to_string(e.peer), "vehicle/2");
    EXPECT_EQ(e.what, "lost");
    EXPECT_LE(e.detected - e.last_heard, 5.0);
    expect_none_lost(o);  // what the lost vehicle took before it went is still in the model
    // Three vehicles map the small test lake: over seeds 7-16 the MSE lies in 0.008-0.084.
    EXPECT_LT(o.mse, 0.1);
  }
}

TEST(Faults, LostZoneNodeIsTakenOverByTheServerAndItsSamplesResent) {
  Harness h;
  h.faults.delay_s = 0.001;
  h.protocol.node_takeover_s = 0.005;  // this lake's exploitation lasts ~30 ms of bus time
  h.crash_at({RoleKind::kNode, 0}, 0.55);
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  bool lost = false, taken_over = false;
  for (const auto& e : o.result.events) {
    lost |= to_string(e.peer) == "node/0" && e.what == "lost";
    taken_over |= to_string(e.peer) == "node/0" && e.what == "zone taken over by the server";
  }
  EXPECT_EQ(o.stats.crashes, 1);
  EXPECT_TRUE(lost);
  EXPECT_TRUE(taken_over);
  const Outcome clean = clean_run();
  EXPECT_LT(o.mse, 1.5 * clean.mse + 1e-4);
}

TEST(Faults, ZoneNodesThatJoinOnlyAfterThePlanGiveTheCleanResult) {
  // aquafel-run starts the nodes with the plan: here they are cut off until 5 s of bus time,
  // long after the switch (the whole clean mission takes well under a second).
  const Outcome clean = clean_run();
  Harness h;
  h.faults.delay_s = 0.001;
  for (int k = 0; k < 4; ++k) h.faults.partitions.push_back({{RoleKind::kNode, k}, 0.0, 5.0});
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  EXPECT_TRUE(o.result.events.empty()) << "a node was declared lost";
  EXPECT_EQ(o.result.mean, clean.result.mean);  // the lock-step mission waited for them
  EXPECT_EQ(o.result.fits, clean.result.fits);
  EXPECT_GT(o.stats.end_s, 5.0);
  expect_none_lost(o);
}

// Nodes slower to join than a command's answer time (answer_s) but within the join lease are
// waited for: the mission is the clean one.
TEST(Faults, ZoneNodesSlowerThanTheAnswerTimeAreWaitedForUntilTheJoinLease) {
  const Outcome clean = clean_run();
  Harness h;
  h.faults.delay_s = 0.001;
  h.protocol.answer_s = 5.0;
  h.protocol.join_lease_s = 30.0;
  for (int k = 0; k < 4; ++k) h.faults.partitions.push_back({{RoleKind::kNode, k}, 0.0, 20.0});
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  EXPECT_TRUE(o.result.events.empty()) << "a node was declared lost: " << to_string(o.result.events.front().peer);
  EXPECT_EQ(o.result.mean, clean.result.mean);
  EXPECT_GT(o.stats.end_s, 20.0);
  expect_none_lost(o);
}

// A fleet that joins one at a time (protocol.join_interval_s, for a narrow radio link): vehicle
// k is due k intervals after the start, and the server waits for the last one's join window;
// without the interval it starts without the late ones.
TEST(Faults, AFleetJoiningOneAtATimeIsWaitedForInItsTurn) {
  const Outcome clean = clean_run();
  for (double interval : {3.0, 0.0}) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.protocol.join_s = 4.0;
    h.protocol.join_interval_s = interval;
    for (int k = 1; k < 4; ++k) h.faults.partitions.push_back({{RoleKind::kVehicle, k}, 0.0, 3.0 * k + 1.0});
    const Outcome o = h.run();
    ASSERT_TRUE(o.finished) << o.failure;
    expect_none_lost(o);
    if (interval > 0) {  // vehicle 3 comes at 10 s, within its window (4 + 3 * 3 s)
      EXPECT_TRUE(o.result.events.empty()) << to_string(o.result.events.front().peer) << " " << o.result.events.front().what;
      EXPECT_EQ(o.result.mean, clean.result.mean);
      EXPECT_GT(o.stats.end_s, 10.0);
    } else {  // the mission started at 4 s with vehicles 0 and 1 only
      EXPECT_NE(o.result.mean, clean.result.mean);
    }
  }
}

// Zone node k is due k join intervals after the plan: its join lease runs from then, so node 3,
// 20 s after the lease of a node due with the plan, is waited for; without the interval it is lost.
TEST(Faults, ZoneNodesJoiningOneAtATimeHaveTheirJoinLeaseFromTheirTurn) {
  const Outcome clean = clean_run();
  for (double interval : {8.0, 0.0}) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.protocol.answer_s = 5.0;
    h.protocol.join_lease_s = 6.0;
    h.protocol.join_interval_s = interval;
    for (int k = 0; k < 4; ++k) h.faults.partitions.push_back({{RoleKind::kNode, k}, 0.0, 4.5 + 8.0 * k});
    const Outcome o = h.run();
    ASSERT_TRUE(o.finished) << o.failure;
    if (interval > 0) {
      expect_none_lost(o);
      EXPECT_TRUE(o.result.events.empty()) << to_string(o.result.events.front().peer) << " " << o.result.events.front().what;
      EXPECT_EQ(o.result.mean, clean.result.mean);
      EXPECT_GT(o.stats.end_s, 28.5);
    } else {
      bool never = false;
      for (const auto& e : o.result.events) never |= to_string(e.peer) == "node/1" && e.what == "never joined";
      EXPECT_TRUE(never);
    }
  }
}

TEST(Faults, ZoneNodeThatNeverJoinsIsLostAfterTheJoinLeaseAndItsZoneTakenOver) {
  Harness h;
  h.faults.delay_s = 0.001;
  h.protocol.join_lease_s = 6.0;
  h.faults.partitions.push_back({{RoleKind::kNode, 1}, 0.0, 1e6});
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  bool never = false, taken_over = false;
  for (const auto& e : o.result.events) {
    if (to_string(e.peer) == "node/1" && e.what == "never joined") {
      never = true;
      EXPECT_GT(e.detected, 6.0);  // the join lease runs from the plan (well under 1 s in)
      EXPECT_LT(e.detected, 7.0);
    }
    taken_over |= to_string(e.peer) == "node/1" && e.what == "zone taken over by the server";
  }
  EXPECT_TRUE(never);
  EXPECT_TRUE(taken_over);
  EXPECT_LT(o.mse, 1.5 * clean_run().mse + 1e-4);
}

TEST(Faults, ZoneNodeRestartRebuildsFromItsJournal) {
  Harness h;
  h.faults.delay_s = 0.001;
  h.protocol.node_takeover_s = 30.0;
  h.crash_at({RoleKind::kNode, 0}, 0.7, 1.0);
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  EXPECT_EQ(o.stats.restarts, 1);
  expect_none_lost(o);
  const Outcome clean = clean_run();
  EXPECT_EQ(o.result.fits, clean.result.fits);
  EXPECT_LT(o.mse, 1.5 * clean.mse + 1e-4);
}

TEST(Faults, ServerRestartResumesFromItsJournalWithTheCleanResult) {
  for (double at : {0.3, 0.7}) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.crash_at({RoleKind::kServer, 0}, at, 3.0);
    const Outcome o = h.run();
    ASSERT_TRUE(o.finished) << "crash at " << at << ": " << o.failure;
    EXPECT_EQ(o.stats.restarts, 1);
    const Outcome clean = clean_run();
    EXPECT_EQ(o.result.mean, clean.result.mean) << "replaying the journal rebuilds the same mission";
  }
}

TEST(Faults, RestartedVehicleResumesItsOdometryAndZone) {
  for (double at : {0.3, 0.7}) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.crash_at({RoleKind::kVehicle, 1}, at, 1.0);  // back within the lease: not even lost
    const Outcome o = h.run();
    ASSERT_TRUE(o.finished) << "crash at " << at << ": " << o.failure;
    EXPECT_EQ(o.stats.restarts, 1);
    bool restarted = false;
    for (const auto& e : o.result.events) restarted |= to_string(e.peer) == "vehicle/1" && e.what == "restarted";
    EXPECT_TRUE(restarted);
    // It went on from the server's record of it, not from its start: the fleet's budget is spent.
    EXPECT_GE(o.result.distances.at(1), 0.9 * h.config.total_distance) << "crash at " << at;
    EXPECT_EQ(o.result.rejected_samples, 0);
    // Its swarm draws start again, so its path differs from the clean run's; on this small lake
    // (33 commands in all) a different exploration path alone changes the MSE by up to ~3x.
    const Outcome clean = clean_run();
    EXPECT_LT(o.mse, 5.0 * clean.mse) << "crash at " << at;
  }
}

TEST(Faults, RestartedVehicleResendsWhatAnEarlierBootTookFromItsJournal) {
  // The durable outbox: boot 1 took three samples, had the first acknowledged and crashed; boot
  // 2 reads the other two back from the journal, sends them to their learner, and drops them once
  // their learner (only it) acknowledges them.
  LoneVehicle lone;
  MemoryJournal journal;
  auto make = [&](std::uint32_t boot) {
    VehicleRoleConfig c;
    c.boot = boot;
    return lone.role(0, {20.5, 30.5}, c, &journal);
  };
  std::uint64_t first_seq = 0;
  {
    auto first = make(1);
    Outbox out;
    first->start(0.0, out);
    first->on_message(Welcome{{RoleKind::kVehicle, 0}, 1, 9, 0, false, false, {}, {}}, 0.0, out);
    for (std::int64_t tick : {1, 3, 5}) first->on_message(Command{tick, CommandKind::kSample, {0}, 0, 0, {}, {}, {}, {}, {}}, 0.0, out);
    ASSERT_EQ(first->unacknowledged(), 3u);
    for (const auto& msg : out.messages())
      if (const auto* sm = std::get_if<SampleMsg>(msg.get()); sm && sm->sample.tick == 1) first_seq = sm->sample.seq;
    first->on_message(SampleAck{2, 0, 1, {first_seq}}, 0.0, out);  // not its learner: ignored
    ASSERT_EQ(first->unacknowledged(), 3u);
    first->on_message(SampleAck{-1, 0, 1, {first_seq}}, 0.0, out);
    ASSERT_EQ(first->unacknowledged(), 2u);
  }  // crashed
  ASSERT_EQ(journal.records().size(), 4u);  // three taken, one acknowledgement
  EXPECT_EQ(VehicleRole::held_in(journal).size(), 2u);
  long every = 0;
  VehicleRole::held_in(journal, [&every](const Sample&) { ++every; });
  EXPECT_EQ(every, 3);
  auto second = make(2);
  Outbox out;
  second->start(10.0, out);
  EXPECT_EQ(second->unacknowledged(), 2u);
  out.clear();
  second->on_message(Welcome{{RoleKind::kVehicle, 0}, 2, 9, 5, false, false, {}, {}}, 10.0, out);
  std::vector<Sample> resent;
  for (const auto& msg : out.messages())
    if (const auto* sm = std::get_if<SampleMsg>(msg.get())) resent.push_back(sm->sample);
  ASSERT_EQ(resent.size(), 2u);
  EXPECT_EQ(resent[0].boot, 1u);
  EXPECT_EQ(resent[0].tick, 3);
  EXPECT_EQ(resent[1].tick, 5);
  second->on_message(SampleAck{-1, 0, 1, {resent[0].seq, resent[1].seq}}, 10.0, out);
  EXPECT_EQ(second->unacknowledged(), 0u);
  EXPECT_TRUE(VehicleRole::held_in(journal).empty());
}

// A repeated command names whom it still waits for: only they answer again (32 vehicles that
// all answered every repeat congested the link the one late answer needed).
TEST(Faults, ARepeatedCommandIsAnsweredAgainOnlyByTheRolesItAwaits) {
  LoneVehicle lone;
  const auto role = lone.role(1, {40.5, 30.5}, VehicleRoleConfig{});
  VehicleRole& v = *role;
  Outbox out;
  v.start(0.0, out);
  v.on_message(Welcome{{RoleKind::kVehicle, 1}, 1, 9, 0, false, false, {}, {}}, 0.0, out);
  auto samples_sent = [&out]() {
    long n = 0;
    for (const auto& msg : out.messages()) n += std::holds_alternative<SampleMsg>(*msg);
    return n;
  };
  out.clear();
  Command c{1, CommandKind::kSample, {0, 1}, 0, 0, {}, {}, {}, {}, {}};
  v.on_message(c, 0.0, out);
  ASSERT_EQ(samples_sent(), 1);
  out.clear();
  c.attempt = 1;
  c.awaited_vehicles = {0};  // vehicle 0's sample is missing, not ours
  v.on_message(c, 0.1, out);
  EXPECT_EQ(samples_sent(), 0);
  c.attempt = 2;
  c.awaited_vehicles = {0, 1};
  v.on_message(c, 0.2, out);
  EXPECT_EQ(samples_sent(), 1);
  EXPECT_TRUE(awaits(Command{}, {RoleKind::kNode, 3}));  // a first attempt asks everyone
}

// Real time: a vehicle whose every attractor is where it is (its best, the swarm's best and the
// zone's maximum, as for a boat at a shore peak) never moves again and never spends its budget;
// the mission waited for it forever (CI, the drift real-time mission, 120 s timeout). After
// stall_steps steps with fresh guidance and less than stall_cells travelled it is done there.
TEST(Faults, RealTimeVehicleHeldStillByItsSwarmIsDoneWhereItIs) {
  LoneVehicle lone;
  auto run = [&](int stall_steps, double* distance) {
    VehicleRoleConfig c;
    c.lockstep = false;
    c.time_scale = 50.0;
    c.guidance_timeout_s = 30.0;
    c.stall_steps = stall_steps;
    Outbox out;
    const auto role = lone.welcomed(c, out);
    VehicleRole& v = *role;
    Guidance g = lone.fleet_guidance(v.agent().state().position);
    g.inertia = 0.0;
    bool done = false;
    for (int i = 0; i < 20000 && !done; ++i) {  // 200 s of wall time: 10,000 mission s
      const double now = 0.01 * i;
      ++g.version;
      v.on_message(GuidanceMsg{i, g, -1, 9}, now, out);
      v.on_time(now, out);
      done = v.agent().state().done;
      out.clear();
    }
    *distance = v.agent().state().distance;
    return done;
  };
  double moved = 0.0;
  EXPECT_TRUE(run(40, &moved));
  EXPECT_LT(moved, 1.0);
  EXPECT_FALSE(run(0, &moved)) << "without the rule the vehicle is never done";
  EXPECT_LT(moved, 1.0);
}

// A vehicle that answered FINISH with every sample acknowledged has nothing left to send. Over a
// slow radio the server's SHUTDOWN (repeated for bye_s) missed the boats, which waited out
// server_gone_s (500 s) and ended with an error. After lease_s of silence it ends by itself, with
// a Bye and no failure; before that it waits.
TEST(Faults, RealTimeVehicleEndsWhenTheServerFallsSilentAfterItsFinishAnswer) {
  LoneVehicle lone;
  lone.m.total_distance = 3;  // done after a few steps
  VehicleRoleConfig c;
  c.lockstep = false;
  c.time_scale = 50.0;
  c.guidance_timeout_s = 1e6;
  c.protocol.lease_s = 4.0;
  c.protocol.server_gone_s = 500.0;
  Outbox out;
  const auto role = lone.welcomed(c, out);
  VehicleRole& v = *role;
  Guidance g = lone.fleet_guidance({40.5, 60.5});
  double now = 0.0;
  for (int i = 0; i < 20000 && !v.agent().state().done; ++i) {
    now = 0.01 * i;
    ++g.version;
    v.on_message(GuidanceMsg{i, g, -1, 9}, now, out);
    // The server acknowledges every sample it is sent.
    for (const auto& msg : out.messages())
      if (const auto* sm = std::get_if<SampleMsg>(msg.get()))
        v.on_message(SampleAck{-1, 0, sm->sample.boot, {sm->sample.seq}}, now, out);
    v.on_time(now, out);
    out.clear();
  }
  ASSERT_TRUE(v.agent().state().done);
  Command finish;
  finish.tick = 77;
  finish.kind = CommandKind::kFinish;
  finish.count = Command::kCollectModels;
  v.on_message(finish, now, out);
  v.on_time(now, out);
  bool answered = false;
  for (const auto& msg : out.messages())
    if (const auto* st = std::get_if<VehicleState>(msg.get())) answered |= st->tick == 77;
  ASSERT_TRUE(answered) << "no FINISH answer: no test";
  out.clear();
  v.on_time(now + 3.0, out);
  EXPECT_FALSE(v.finished()) << "ended before lease_s of silence";
  v.on_time(now + 4.5, out);
  EXPECT_TRUE(v.finished());
  EXPECT_EQ(v.failure(), "");
  bool bye = false;
  for (const auto& msg : out.messages()) bye |= std::get_if<Bye>(msg.get()) != nullptr;
  EXPECT_TRUE(bye);
}

// The same for a zone node once it has sent its zone model (FINISH): after lease_s of the
// server's silence it ends with a Bye and no failure; before that it waits.
TEST(Faults, RealTimeNodeEndsWhenTheServerFallsSilentAfterItSentItsModel) {
  const ZonePlan plan = clean_run().plan;
  ASSERT_GE(plan.zones.size(), 1);
  NodeRoleConfig c;
  c.lockstep = false;
  c.protocol.lease_s = 4.0;
  c.protocol.server_gone_s = 500.0;
  const MissionConfig m = mission();
  NodeRole node(lake().map, m, 0, c);
  Outbox out;
  node.start(0.0, out);
  node.on_message(Welcome{{RoleKind::kNode, 0}, c.boot, 9, 0, true, false, {}, {}}, 0.0, out);
  node.on_message(PlanMsg{5, plan}, 0.1, out);
  node.on_message(ExplorationData{ExplorationData::kEveryZone, 5, {}}, 0.1, out);
  ASSERT_TRUE(node.active()) << "the node did not start its zone: no test";
  Command finish;
  finish.tick = 77;
  finish.kind = CommandKind::kFinish;
  finish.count = Command::kCollectModels;
  out.clear();
  node.on_message(finish, 1.0, out);
  node.on_time(1.0, out);
  bool model = false;
  for (const auto& msg : out.messages())
    if (const auto* zm = std::get_if<ZoneModelMsg>(msg.get())) model |= zm->tick == 77;
  ASSERT_TRUE(model) << "no zone model for FINISH: no test";
  out.clear();
  node.on_time(4.0, out);
  EXPECT_FALSE(node.finished()) << "ended before lease_s of silence";
  node.on_time(5.5, out);
  EXPECT_TRUE(node.finished());
  EXPECT_EQ(node.failure(), "");
  bool bye = false;
  for (const auto& msg : out.messages()) bye |= std::get_if<Bye>(msg.get()) != nullptr;
  EXPECT_TRUE(bye);
}

// Real time: a restarted vehicle's mission clock goes on from its first boot's (journaled), so
// its samples' clock, and the drifting field it reads, do not start again from 0; a vehicle the
// server does not know (a new mission) starts a new clock.
TEST(Faults, RealTimeRestartedVehicleKeepsTheMissionClock) {
  LoneVehicle lone;
  MemoryJournal journal;
  auto boot = [&](std::uint32_t b, double now, bool journaled, bool rejoins) {
    VehicleRoleConfig c;
    c.lockstep = false;
    c.time_scale = 50.0;  // cells of 100 m at 2 m/s: one unit of clock is 1 s of wall time
    c.boot = b;
    const auto role = lone.role(0, {20.5, 30.5}, c, journaled ? &journal : nullptr);
    VehicleRole& v = *role;
    Outbox out;
    v.start(now, out);
    // The server knows the state of a vehicle that rejoins its mission.
    VehicleState st;
    st.vehicle = 0;
    st.position = {20.5, 30.5};
    v.on_message(Welcome{{RoleKind::kVehicle, 0}, b, 9, 0, false, rejoins, st, {}}, now, out);
    for (const auto& msg : out.messages())
      if (const auto* sm = std::get_if<SampleMsg>(msg.get())) return sm->sample.clock;
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(boot(1, 100.0, true, false), 0.0);  // the first boot starts the clock
  EXPECT_NEAR(boot(2, 120.0, true, true), 20.0, 1e-9) << "20 s later, after a restart";
  EXPECT_NEAR(boot(3, 130.0, true, true), 30.0, 1e-9);
  EXPECT_DOUBLE_EQ(boot(4, 130.0, false, true), 0.0);  // no journal: its own clock
  // A new mission (the server does not know the vehicle) starts a new clock, and journals it.
  EXPECT_DOUBLE_EQ(boot(5, 500.0, true, false), 0.0);
  EXPECT_NEAR(boot(6, 510.0, true, true), 10.0, 1e-9);
}

// Lock-step: a zone node's answers are lost for a while, so the server repeats its commands
// naming that node and its zone's vehicles only; the mission is the clean one.
TEST(Faults, RepeatsThatNameOnlyTheAwaitedRolesGiveTheCleanResult) {
  const Outcome clean = clean_run();
  Harness h;
  h.faults.delay_s = 0.001;
  h.faults.withheld.push_back({{RoleKind::kNode, 2}, "fit_report", 0.0, 2.0});
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  EXPECT_TRUE(o.result.events.empty()) << "a peer was declared lost";
  EXPECT_EQ(o.result.mean, clean.result.mean);
  EXPECT_GT(o.stats.end_s, 2.0);
  expect_none_lost(o);
}

TEST(Faults, PartitionedVehicleRejoinsAfterThirtySeconds) {
  Harness h;
  h.faults.delay_s = 0.001;
  h.faults.partitions.push_back({{RoleKind::kVehicle, 1}, 0.5, 30.5});
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  const Outcome clean = clean_run();
  EXPECT_LT(o.mse, 1.5 * clean.mse + 1e-4);
}

// Under loss Fast DDS may match a vehicle's hello writer seconds before its state and heartbeat
// writers (discovery data is repaired at 1 s heartbeats): the server then hears the hello and
// nothing else for a while. That is discovery, not a lost vehicle: the join lease covers it.
TEST(Faults, PeerHeardOnlyByItsHelloIsNotLostWhileItsEndpointsAreDiscovered) {
  const Outcome clean = clean_run();
  Harness h;
  h.faults.delay_s = 0.001;
  h.faults.partitions.push_back({{RoleKind::kVehicle, 2}, 0.0015, 6.0});  // just after its hello, for 6 s
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  EXPECT_TRUE(o.result.events.empty()) << to_string(o.result.events.front().peer) << " " << o.result.events.front().what;
  EXPECT_EQ(o.result.mean, clean.result.mean);
  // With the ordinary lease instead, the same vehicle is declared lost.
  h.protocol.join_lease_s = h.protocol.lease_s;
  const Outcome short_lease = h.run();
  ASSERT_FALSE(short_lease.result.events.empty());
  EXPECT_EQ(short_lease.result.events.front().what, "lost");
}

// Lock-step: a vehicle is heard (heartbeats) but its answers do not arrive for 20 s, as when the
// topics of its states and samples are still being matched (secured, at 20 % loss: 15 s for the
// first command in CI). It has not answered a command yet, so it has the join window, not
// answer_s: it is not declared lost, and the mission is the clean one.
TEST(Faults, VehicleHeardButNotYetAnsweringHasTheJoinWindow) {
  const Outcome clean = clean_run();
  auto run = [](double from_s) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.protocol.answer_s = 5.0;
    for (const char* m : {"vehicle_state", "sample"})
      h.faults.withheld.push_back({{RoleKind::kVehicle, 2}, m, from_s, from_s + 20.0});
    return h.run();
  };
  const Outcome o = run(0.0);
  ASSERT_TRUE(o.finished) << o.failure;
  EXPECT_TRUE(o.result.events.empty()) << to_string(o.result.events.front().peer) << " " << o.result.events.front().what;
  EXPECT_EQ(o.result.mean, clean.result.mean);
  expect_none_lost(o);
  // Once it has answered, answer_s holds again: the same 20 s later in the mission, it is lost.
  const Outcome later = run(clean.stats.end_s / 2);
  bool lost = false;
  for (const auto& e : later.result.events) lost |= to_string(e.peer) == "vehicle/2" && e.what == "lost";
  EXPECT_TRUE(lost);
}

TEST(Faults, ServerComputingLongerThanItsLeasesLosesNoPeer) {
  // The server computes for 20 s in one call mid-mission (a fit on a large lake), longer than
  // the lease (4 s) and the answer deadline (15 s): what the fleet sent meanwhile is queued, so
  // nobody is lost and the mission is the clean one. A vehicle computing as long is silent for
  // the server, and is lost (the fault bites).
  const Outcome clean = clean_run();
  auto run = [&](Address who) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.faults.busy.push_back({who, clean.stats.end_s / 2, 20.0});
    return h.run();
  };
  const Outcome o = run({RoleKind::kServer, 0});
  ASSERT_TRUE(o.finished) << o.failure;
  EXPECT_TRUE(o.result.events.empty()) << to_string(o.result.events.front().peer) << " " << o.result.events.front().what;
  EXPECT_EQ(o.result.mean, clean.result.mean);
  EXPECT_EQ(o.result.samples, clean.result.samples);
  expect_none_lost(o);
  EXPECT_GT(o.stats.end_s, clean.stats.end_s + 19.0);  // the computing took its time
  const Outcome v = run({RoleKind::kVehicle, 2});
  bool lost = false;
  for (const auto& e : v.result.events) lost |= to_string(e.peer) == "vehicle/2" && e.what == "lost";
  EXPECT_TRUE(lost);
}

TEST(Faults, FleetLostForNotAnsweringWaitsForAVehicleInsteadOfEndingTheMission) {
  // Every vehicle heard (its heartbeats) but not answering for 20 s, longer than answer_s
  // (15 s): the whole fleet is declared lost at once. The next step must wait for a vehicle to
  // come back (as when their leases expire), not be computed with every vehicle done, which
  // ended the mission there.
  const Outcome clean = clean_run();
  Harness h;
  h.faults.delay_s = 0.001;
  const double from = clean.stats.end_s / 3;
  for (int v = 0; v < 4; ++v)
    for (const char* m : {"vehicle_state", "sample"}) h.faults.withheld.push_back({{RoleKind::kVehicle, v}, m, from, from + 20.0});
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  int lost = 0;
  for (const auto& e : o.result.events) lost += e.what == "lost";
  EXPECT_GE(lost, 4);  // the fault bites: the fleet was lost
  const auto& d = o.result.distances;
  EXPECT_GE(*std::max_element(d.begin(), d.end()), h.config.total_distance - 1.0);  // and it went on to its budget
  EXPECT_GE(o.result.samples, clean.result.samples * 9 / 10);
  expect_none_lost(o);
}

/// Real-time roles on the in-memory bus (virtual clock, 50x); `node_boot` offsets the nodes' boots.
MissionRoleHooks realtime(std::uint32_t node_boot = 0);

// A sample a zone node refuses (here: above the sensor's range, near the peaks) is acknowledged
// and counted as delivered and rejected: the server counts it from the node's running total of
// refusals. It was counted as neither, so the run reported it lost.
TEST(Faults, ZoneSamplesANodeRefusesCountAsRejectedNotLost) {
  for (bool real_time : {false, true}) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.config.sensor_range_set = true;
    h.config.sensor_range_lo = 0.0;
    h.config.sensor_range_hi = 0.6;
    if (real_time) h.extra = realtime();
    const Outcome o = h.run();
    ASSERT_TRUE(o.finished) << o.failure;
    // All of them by the zone nodes (without the node's count the run lost 6 of 60 here).
    ASSERT_GT(o.result.delivery.rejected, 0) << "the range refuses nothing: no test";
    EXPECT_EQ(o.result.delivery.accepted + o.result.delivery.rejected, o.taken) << (real_time ? "real time" : "lock-step");
    EXPECT_EQ(o.result.delivery.rejected, o.result.rejected_samples);
  }
}

MissionRoleHooks realtime(std::uint32_t node_boot) {
  MissionRoleHooks rt;
  rt.server_config = [](ServerRoleConfig& c) { c.lockstep = false; };
  rt.node_config = [node_boot](int, NodeRoleConfig& c) {
    c.lockstep = false;
    c.boot += node_boot;
  };
  rt.vehicle_config = [](int, VehicleRoleConfig& c) {
    c.lockstep = false;
    c.time_scale = 50.0;  // 6 km at 2 m/s: 60 s of bus time
    c.guidance_timeout_s = 30.0;
  };
  return rt;
}

/// The fault-free real-time mission the real-time fault runs compare with.
Outcome realtime_clean_run() {
  Harness h;
  h.faults.delay_s = 0.001;
  h.extra = realtime();
  return h.run();
}

// Real time: the fleet moves off together. The server's first guidance waits for every joined
// vehicle's answer to its welcome (its first state), so a vehicle whose answer is late (here
// withheld for 10 s of bus time, 500 mission s) does not start half its exploration behind the
// others (CI, realtime_loss: two welcomes 9 s late, 48 exploration samples at the switch
// instead of about 75, lake MSE 0.0060).
TEST(Faults, RealTimeFleetMovesOffTogether) {
  auto second_samples = [](bool late) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.extra = realtime();
    if (late) h.faults.withheld.push_back({{RoleKind::kVehicle, 1}, "vehicle_state", 0.0, 10.0});
    std::map<int, std::vector<double>> at;
    h.on_sample = [&at](int v, const Sample&, double mission_s) { at[v].push_back(mission_s); };
    const Outcome o = h.run();
    EXPECT_TRUE(o.finished) << o.failure;
    expect_none_lost(o);
    std::vector<double> second;
    for (auto& [v, t] : at) second.push_back(t.size() > 1 ? t[1] : -1.0);
    return second;
  };
  const auto clean = second_samples(false), late = second_samples(true);
  ASSERT_EQ(late.size(), 4u);
  for (double t : clean) EXPECT_LT(t, 500.0);   // moving at once
  for (double t : late) EXPECT_GT(t, 500.0);    // every vehicle waited for vehicle 1's answer
}

// Real time: a zone node whose guidance reaches its vehicles only long after the plan (a node
// joining over a 64 kbit/s radio took 100 s; here node 1's guidance is withheld for 12 s of bus
// time, 20 failsafe timeouts). The server guides the zone meanwhile with the guidance the node
// starts from, so no vehicle's guidance goes stale and the zone's vehicles sample on; their
// samples go to the node all the same, and none is lost. The hand-over is measured first on a
// clean run (the switch's bus time), then withheld from before the switch.
TEST(Faults, RealTimeServerGuidesAZoneUntilItsNodeGuides) {
  const Outcome clean = realtime_clean_run();
  ASSERT_TRUE(clean.finished) << clean.failure;
  ASSERT_GT(clean.switch_s, 0.0);
  for (const auto& [v, n] : clean.failsafe_trips) EXPECT_EQ(n, 0) << "clean run, vehicle " << v;

  Harness h;
  h.faults.delay_s = 0.001;
  h.extra = realtime();
  const double until = clean.switch_s + 12.0;
  h.faults.withheld.push_back({{RoleKind::kNode, 1}, "guidance", 0.0, until});
  std::map<int, std::vector<double>> sampled_at;  // vehicle -> mission seconds of its samples
  h.on_sample = [&sampled_at](int v, const Sample& s, double mission_s) {
    (void)s;
    sampled_at[v].push_back(mission_s);
  };
  std::vector<std::pair<double, std::string>> stand_in;  // the server's log of its stand-ins
  h.extra.server = [&stand_in, &h](ServerRole& s) {
    s.on_log = [&stand_in, &h](const std::string& line) {
      if (line.rfind("zone ", 0) == 0 && line.find("guides its vehicles") != std::string::npos)
        stand_in.push_back({h.now_s, line});
    };
  };
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  expect_none_lost(o);
  const auto& a = o.plan.assignment;
  ASSERT_GE(o.plan.zones.size(), 2) << "no zone 1: no test";
  std::vector<int> members;
  for (int v = 0; v < static_cast<int>(a.size()); ++v)
    if (a[static_cast<std::size_t>(v)] == 1) members.push_back(v);
  ASSERT_FALSE(members.empty());
  for (int v = 0; v < 4; ++v) {
    EXPECT_EQ(o.failsafe_trips.count(v) ? o.failsafe_trips.at(v) : 0, 0) << "vehicle " << v;
    EXPECT_EQ(o.vehicle_failures.at(static_cast<std::size_t>(v)), "") << "vehicle " << v;
  }
  // Zone 1's vehicles moved and sampled through the gap (mission time = 50 x bus time here).
  for (int v : members) {
    int n = 0;
    for (double t : sampled_at[v]) n += t > 50.0 * (o.switch_s + 1.0) && t < 50.0 * (until - 1.0);
    EXPECT_GT(n, 0) << "vehicle " << v << " took no sample while its node's guidance was withheld";
  }
  for (const auto& e : o.result.events) ADD_FAILURE() << to_string(e.peer) << " " << e.what;
  // The server stood in for node 1 from the switch, and stopped once the node's guidance came;
  // the other nodes guided at once (their stand-in, if any, ended within a second).
  bool began = false, ended = false;
  for (const auto& [t, line] : stand_in) {
    if (line == "zone 1: the server guides its vehicles until its node does") began = true;
    if (line == "zone 1: its node guides its vehicles") {
      ended = true;
      EXPECT_GT(t, until);
      EXPECT_LT(t, until + 3.0);
    }
  }
  EXPECT_TRUE(began);
  EXPECT_TRUE(ended);
}

// Real time: a sample its learner has not acknowledged is resent after resend_s, the wait
// doubling up to resend_max_s. Over DDS each resend is one more sample in the vehicle's
// transient-local history, which a zone node that matches late gets at once: resent every second
// to a node that joined 150 s after the plan over a 64 kbit/s radio, one vehicle's samples never
// got through (docs/benchmarks.md, "64 kbit/s vehicle links"). Here node 1 is cut off until 30 s
// of bus time after the switch (1500 mission s) while the server's interim guidance keeps its
// zone's vehicles sampling: each sample goes to it a few times in that gap, not once a second,
// all of them go again as soon as the node guides, and every one is learned.
TEST(Faults, RealTimeResendsToAnAbsentNodeBackOff) {
  const Outcome clean = realtime_clean_run();
  ASSERT_TRUE(clean.finished) << clean.failure;
  ASSERT_GT(clean.switch_s, 0.0);

  Harness h;
  h.faults.delay_s = 0.001;
  h.extra = realtime();
  h.protocol.join_lease_s = 120.0;  // the node is late, not lost
  const double until = clean.switch_s + 30.0;
  h.faults.partitions.push_back({{RoleKind::kNode, 1}, 0.0, until});
  std::map<std::tuple<int, std::uint32_t, std::uint64_t>, std::vector<double>> sent;  // to node 1, bus s
  h.on_publish = [&sent](const Address& from, const Message& m, double now) {
    const auto* s = std::get_if<SampleMsg>(&m);
    if (from.role == RoleKind::kVehicle && s && s->learner == 1) sent[{from.id, s->sample.boot, s->sample.seq}].push_back(now);
  };
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  expect_none_lost(o);
  for (const auto& e : o.result.events) ADD_FAILURE() << to_string(e.peer) << " " << e.what;
  ASSERT_FALSE(sent.empty()) << "no sample for node 1: no test";
  const ProtocolConfig& pc = h.protocol;
  const int doublings = static_cast<int>(std::ceil(std::log2(pc.resend_max_s / pc.resend_s)));
  int long_waits = 0;
  for (const auto& [key, times] : sent) {
    std::vector<double> in_gap;
    for (double t : times)
      if (t < until) in_gap.push_back(t);
    if (in_gap.size() < 2) continue;
    const double span = in_gap.back() - in_gap.front();
    // The first send, the doublings up to the cap, then one per resend_max_s (plus a wake's slack).
    EXPECT_LE(static_cast<double>(in_gap.size()), 2.0 + doublings + span / pc.resend_max_s)
        << "vehicle " << std::get<0>(key) << " sample " << std::get<2>(key) << ": " << in_gap.size()
        << " sends in " << span << " s";
    for (std::size_t i = 2; i < in_gap.size(); ++i)
      EXPECT_GE(in_gap[i] - in_gap[i - 1], std::min(in_gap[i - 1] - in_gap[i - 2], pc.resend_max_s) - 0.06)
          << "vehicle " << std::get<0>(key) << " sample " << std::get<2>(key) << ": the wait shrank";
    long_waits += span > 2.0 * pc.resend_max_s;
    // Once the node guides again its vehicle sends what waited for it at once, not after the
    // rest of the backoff's wait (up to resend_max_s).
    const bool again_soon = std::any_of(times.begin(), times.end(), [&](double t) { return t >= until && t < until + 2.0; });
    EXPECT_TRUE(again_soon) << "vehicle " << std::get<0>(key) << " sample " << std::get<2>(key)
                            << ": not resent within 2 s of the node's return";
    if (std::getenv("AQUAFEL_TEST_LOG")) {
      std::fprintf(stderr, "v%d s%llu:", std::get<0>(key), static_cast<unsigned long long>(std::get<2>(key)));
      for (double t : times) std::fprintf(stderr, " %.2f", t);
      std::fprintf(stderr, "\n");
    }
  }
  EXPECT_GT(long_waits, 0) << "no sample waited long for node 1: no test";
}

// Real time: a zone node that never joins is lost after its join lease, and the server takes
// its zone over node_takeover_s later. Its vehicles, which its node never guided, keep the
// server's interim guidance until then (20 failsafe timeouts here): none trips, and every
// sample they took goes to the server once it learns the zone.
TEST(Faults, RealTimeServerGuidesAZoneWhoseNodeNeverJoinsUntilItTakesItOver) {
  Harness h;
  h.faults.delay_s = 0.001;
  h.extra = realtime();
  h.protocol.join_lease_s = 4.0;
  h.protocol.node_takeover_s = 12.0;  // 600 mission s: 20 failsafe timeouts
  h.faults.partitions.push_back({{RoleKind::kNode, 1}, 0.0, 1e6});
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  expect_none_lost(o);
  ASSERT_GE(o.plan.zones.size(), 2) << "no zone 1: no test";
  bool never = false, taken_over = false;
  for (const auto& e : o.result.events) {
    never |= to_string(e.peer) == "node/1" && e.what == "never joined";
    taken_over |= to_string(e.peer) == "node/1" && e.what == "zone taken over by the server";
  }
  EXPECT_TRUE(never);
  EXPECT_TRUE(taken_over);
  for (int v = 0; v < 4; ++v) {
    EXPECT_EQ(o.failsafe_trips.count(v) ? o.failsafe_trips.at(v) : 0, 0) << "vehicle " << v;
    EXPECT_EQ(o.vehicle_failures.at(static_cast<std::size_t>(v)), "") << "vehicle " << v;
  }
}

// Spare vehicles (improved: fewer zones than vehicles, one vehicle per zone) follow the server's
// exploration guidance after the switch, in lock-step and in real time, and through a server
// restart in exploitation: the mission completes, none is lost, and every spare travels about its
// budget (a spare with no guidance would hold position until the failsafe ends it).
TEST(Faults, SpareVehiclesExploreUnderTheServerInRealTimeAndThroughARestart) {
  for (int variant = 0; variant < 3; ++variant) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.config.zones.threshold_fraction = 0.6;  // two zones for four vehicles on this lake
    if (variant > 0) h.extra = realtime();
    if (variant == 2) h.crash_at({RoleKind::kServer, 0}, 0.7, 0.5);
    const Outcome o = h.run();
    ASSERT_TRUE(o.finished) << variant << ": " << o.failure;
    expect_none_lost(o);
    const auto& a = o.plan.assignment;
    const long spares = std::count(a.begin(), a.end(), -1);
    EXPECT_EQ(spares, 4 - o.plan.zones.size()) << variant;
    EXPECT_GE(spares, 1) << variant;
    for (int v = 0; v < 4; ++v) {
      EXPECT_EQ(o.vehicle_failures.at(static_cast<std::size_t>(v)), "") << variant << " vehicle " << v;
      if (a[static_cast<std::size_t>(v)] < 0) {
        EXPECT_GT(o.result.distances.at(static_cast<std::size_t>(v)), 60.0 - 3.0) << variant;
      }
    }
  }
}

// Real time on the in-memory bus (virtual clock). The server takes a lost node's zone over and
// guides it; the zone's vehicle, holding since its guidance went stale, follows the server's
// guidance whatever the order of the two learners' boot ids (their guidance stamps start from
// their boots: a node with the larger boot once made the vehicle ignore the server forever).
TEST(Faults, RealTimeTakeOverGuidesTheZonesVehicleWhateverTheBootOrder) {
  const Outcome c = realtime_clean_run();
  ASSERT_TRUE(c.finished) << c.failure;
  for (std::uint32_t node_boot : {0u, 1000u}) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.protocol.node_takeover_s = 1.0;
    h.crash_at({RoleKind::kNode, 0}, 0.55);
    h.extra = realtime(node_boot);
    const Outcome o = h.run();
    ASSERT_TRUE(o.finished) << "node boot " << node_boot << ": " << o.failure;
    bool taken_over = false;
    for (const auto& e : o.result.events) taken_over |= e.what == "zone taken over by the server";
    EXPECT_TRUE(taken_over) << "node boot " << node_boot;
    EXPECT_EQ(o.stats.crashes, 1);
    expect_none_lost(o);
    // The zone was held for the lease and the take-over time, then learned by the server.
    EXPECT_LT(o.mse, 1.5 * c.mse) << "node boot " << node_boot << ", clean " << c.mse;
  }
}

// Real time: the server is killed after the switch and restarted; its journal holds the samples
// it learned and the zone nodes' fits, so nothing taken is lost and nothing is counted twice.
TEST(Faults, RealTimeServerRestartResumesFromItsJournalWithNothingLost) {
  Harness h;
  h.faults.delay_s = 0.001;
  h.crash_at({RoleKind::kServer, 0}, 0.7, 0.5);
  h.extra = realtime();
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  EXPECT_EQ(o.stats.crashes, 1);
  expect_none_lost(o);
  EXPECT_EQ(o.result.delivery.accepted + o.result.delivery.rejected, o.taken);
}

// Real time: the server is killed right after the phase switch and restarted. Its journal holds
// the fleet's states only once a second, so the switch record holds the states the plan's
// assignment came from: the restarted server replays the plan the fleet has, and its result says
// what the switch had.
TEST(Faults, RealTimeServerRestartAtTheSwitchKeepsThePlanTheFleetHas) {
  auto run = [](bool restart) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.extra = realtime();
    h.extra.vehicle_config = [](int, VehicleRoleConfig& c) {
      c.lockstep = false;
      c.time_scale = 400.0;
      c.guidance_timeout_s = 120.0;
    };
    if (restart) {
      FaultPlan::Crash c;
      c.who = {RoleKind::kServer, 0};
      c.restart_after_s = 0.5;
      c.when = [&h]() {
        auto* s = h.bus ? dynamic_cast<ServerRole*>(h.bus->role({RoleKind::kServer, 0})) : nullptr;
        return s && s->mission().phase() != Phase::kExploration;
      };
      h.faults.crashes.push_back(c);
    }
    return h.run();
  };
  const Outcome clean = run(false);
  ASSERT_TRUE(clean.finished) << clean.failure;
  const Outcome o = run(true);
  ASSERT_TRUE(o.finished) << o.failure;
  EXPECT_EQ(o.stats.crashes, 1);
  EXPECT_EQ(o.plan.assignment, clean.plan.assignment);
  EXPECT_EQ(o.plan.zones.centre, clean.plan.zones.centre);
  EXPECT_EQ(o.result.switch_samples, clean.result.switch_samples);  // the replayed switch says so too
  expect_none_lost(o);
  EXPECT_LT(o.mse, 1.5 * clean.mse) << "clean " << clean.mse;
}

// Real time: one vehicle's samples do not reach the server for a while around the phase switch
// (at 20 % loss they wait in its outbox for a resend; after a server restart, until the fleet
// has rejoined). The switch computes the zones from the exploration samples, so it waits until
// no vehicle holds one (VehicleState::unacked): it has every sample a clean run's switch has.
// (Switching without them left a true peak without a zone: CI realtime_loss, MSE 0.0072.)
TEST(Faults, RealTimeSwitchWaitsForTheExplorationSamplesInFlight) {
  const Outcome c = realtime_clean_run();
  ASSERT_TRUE(c.finished) << c.failure;
  Harness h;
  h.faults.delay_s = 0.001;
  h.extra = realtime();
  h.faults.withheld.push_back({{RoleKind::kVehicle, 1}, "sample", 0.35 * c.stats.end_s, 0.55 * c.stats.end_s});
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  expect_none_lost(o);
  EXPECT_GE(o.result.switch_samples, c.result.switch_samples);
}

// Real time, lossy: a zone node the vehicles reach but the server never hears (its hello and
// heartbeats lost: secured discovery under loss matched it one way only) learns and acknowledges
// its zone's samples, and the server, which never counted them, takes the zone over after the
// join lease. The zone's vehicles must resend those samples to the server until it acknowledges
// them: sent once, a fifth were lost on the way (CI, realtime_loss: delivery lost 20 of 161).
TEST(Faults, RealTimeZoneTakenFromANodeTheServerNeverHeardLosesNoSampleUnderLoss) {
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    Harness h;
    h.seed = seed;
    h.faults.delay_s = 0.001;
    h.faults.drop = 0.2;
    h.protocol.join_lease_s = 6.0;
    h.protocol.node_takeover_s = 1.0;
    for (const char* what : {"hello", "heartbeat"}) h.faults.withheld.push_back({{RoleKind::kNode, 0}, what, 0.0, 1e6});
    h.extra = realtime();
    const Outcome o = h.run();
    ASSERT_TRUE(o.finished) << "seed " << seed << ": " << o.failure;
    bool taken_over = false;
    for (const auto& e : o.result.events) taken_over |= to_string(e.peer) == "node/0" && e.what == "zone taken over by the server";
    EXPECT_TRUE(taken_over) << "seed " << seed;
    EXPECT_EQ(o.result.delivery.accepted + o.result.delivery.rejected, o.taken) << "seed " << seed;
    expect_none_lost(o);
  }
}

// Real time: a zone node dies and the server takes its zone over; then the server is killed and
// restarted. Its journal says the zone is its own, so the zone's samples replay into the hosted
// model and the mission ends with the map of a take-over without a restart.
TEST(Faults, RealTimeServerRestartAfterATakeOverStillLearnsTheZone) {
  auto run = [](bool restart) {
    Harness h;
    h.faults.delay_s = 0.001;
    h.protocol.node_takeover_s = 1.0;
    h.crash_at({RoleKind::kNode, 0}, 0.45);
    if (restart) h.crash_at({RoleKind::kServer, 0}, 0.8, 0.5);
    h.extra = realtime();
    return h.run();
  };
  const Outcome once = run(false);
  ASSERT_TRUE(once.finished) << once.failure;
  const Outcome o = run(true);
  ASSERT_TRUE(o.finished) << o.failure;
  EXPECT_EQ(o.stats.crashes, 2);
  expect_none_lost(o);
  int taken_over = 0;
  for (const auto& e : o.result.events) taken_over += e.what == "zone taken over by the server";
  EXPECT_EQ(taken_over, 1) << "the restarted server took the zone over again instead of resuming it";
  EXPECT_LT(o.mse, 1.2 * once.mse) << "take-over without a restart: " << once.mse;
}

// A restarted server is a new participant that the fleet must discover (secured: authenticate)
// again, which took more than the 15 s join lease on a loaded machine. The peers it knew from
// its journal have the whole join window to be heard: here every zone node is cut off for 20 s
// around the restart, and none is declared lost or has its zone taken.
TEST(Faults, RestartedServerGivesTheNodesItKnewTheJoinWindow) {
  Harness h;
  h.faults.delay_s = 0.001;
  h.extra = realtime();
  FaultPlan::Crash c;
  c.who = {RoleKind::kServer, 0};
  c.at_s = 40.0;
  c.restart_after_s = 0.5;
  h.faults.crashes.push_back(c);
  for (int k = 0; k < 4; ++k) h.faults.partitions.push_back({{RoleKind::kNode, k}, 40.0, 60.0});
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  expect_none_lost(o);
  for (const auto& e : o.result.events) {
    EXPECT_NE(e.what, "lost") << to_string(e.peer);
    EXPECT_NE(e.what, "zone taken over by the server") << to_string(e.peer);
  }
}

// A vehicle cut off near the end of a lock-step mission is declared lost (it did not answer for
// answer_s) and the mission finishes without it; the link heals just after. The server repeats
// SHUTDOWN for bye_s to every peer that joined, lost or not, so the vehicle ends with the
// mission instead of waiting out server_gone_s and failing. (A starved 16-ASV run declared every
// vehicle lost at FINISH; they all waited 300 s for a server that had gone.)
TEST(Faults, VehicleDeclaredLostAtTheEndStillGetsTheShutdown) {
  Harness clean;
  clean.faults.delay_s = 0.001;
  const Outcome c = clean.run();
  ASSERT_TRUE(c.finished) << c.failure;
  const double end = c.stats.end_s;
  Harness h;
  h.faults.delay_s = 0.001;
  h.protocol.answer_s = 1.0;
  h.protocol.server_gone_s = 30.0;
  // Cut off from the mission's middle (it lasts under 0.1 s of bus time): lost after answer_s,
  // the rest runs without it in a few ms, and the heal falls inside bye_s after the end.
  h.faults.partitions.push_back({{RoleKind::kVehicle, 1}, end / 2, end / 2 + 2 * h.protocol.answer_s + 0.5});
  const Outcome o = h.run();
  ASSERT_TRUE(o.finished) << o.failure;
  bool lost = false;
  for (const auto& e : o.result.events) lost |= e.peer == Address{RoleKind::kVehicle, 1} && e.what == "lost";
  ASSERT_TRUE(lost) << "the partition did not make vehicle/1 lost: adjust its window (clean end " << end << " s)";
  ASSERT_EQ(o.vehicle_failures.size(), 4u);
  for (std::size_t v = 0; v < o.vehicle_failures.size(); ++v)
    EXPECT_EQ(o.vehicle_failures[v], "") << "vehicle/" << v;
  EXPECT_LT(o.stats.end_s, end + 10.0) << "a vehicle waited for the server that had gone";
}

}  // namespace
}  // namespace aquafel
