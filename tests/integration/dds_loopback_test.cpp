// DDS adapter on loopback: two participants in one process, each test on its own domain, every
// wait bounded. Intraprocess delivery is switched off so samples really cross the transport.
#include <gtest/gtest.h>

#include <algorithm>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "aquafel/dds/bus.hpp"
#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/dds/participant.hpp"
#include "aquafel_idl/guidancePubSubTypes.h"
#include "aquafel_idl/vehiclePubSubTypes.h"

namespace aquafel::dds {
namespace {

using namespace std::chrono_literals;

constexpr auto kDiscovery = 10s;  // bounded; loopback discovery takes ~0.1 s
constexpr auto kDelivery = 15s;

class DdsLoopback : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { set_intraprocess_delivery(false); }
};

Sample make_sample(int i, int vehicles) {
  Sample s;
  s.vehicle = i % vehicles;
  s.boot = 1;
  s.seq = static_cast<std::uint64_t>(i);
  s.tick = i / vehicles;
  s.position = {0.5 + i, 100.25 - i * 0.125};
  s.value = std::sin(i * 0.1);
  return s;
}

TEST_F(DdsLoopback, SamplesKeepAllReliableAllArriveInOrder) {
  constexpr int kDomain = 101, kVehicles = 20, kSamples = 500;  // > 10 instances (Fast DDS default)
  Participant vehicle(kDomain, "vehicles");
  Participant server(kDomain, "server");
  Writer<aquafel_idl::Sample> writer(vehicle);
  Reader<aquafel_idl::Sample> reader(server);
  ASSERT_TRUE(writer.wait_for_readers(1, kDiscovery));
  ASSERT_TRUE(reader.wait_for_writers(1, kDiscovery));

  std::uint64_t bytes = 0;
  for (int i = 0; i < kSamples; ++i) {
    const auto w = to_idl(make_sample(i, kVehicles), i % 3 - 1);
    bytes += writer.serialized_size(w);
    ASSERT_TRUE(writer.write(w)) << i;
  }
  std::vector<aquafel_idl::Sample> got;
  EXPECT_EQ(reader.take_n(got, kSamples, kDelivery), static_cast<std::size_t>(kSamples));
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kSamples));
  for (int i = 0; i < kSamples; ++i) {
    const Sample s = from_idl(got[i]);
    const Sample e = make_sample(i, kVehicles);
    ASSERT_EQ(s.seq, e.seq) << "out of order at " << i;
    EXPECT_EQ(s.vehicle, e.vehicle);
    EXPECT_EQ(s.position, e.position);
    EXPECT_EQ(s.value, e.value);
    EXPECT_EQ(got[i].learner(), i % 3 - 1);
  }
  EXPECT_TRUE(writer.wait_for_acks(5s));
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(reader.available(), 0u);  // nothing duplicated

  const TrafficEntry sent = vehicle.traffic_report().at("aquafel/sample");
  const TrafficEntry recv = server.traffic_report().at("aquafel/sample");
  EXPECT_EQ(sent.sent_messages, static_cast<std::uint64_t>(kSamples));
  EXPECT_EQ(sent.sent_bytes, bytes);
  EXPECT_EQ(recv.received_messages, static_cast<std::uint64_t>(kSamples));
  EXPECT_EQ(recv.received_bytes, bytes);
  EXPECT_EQ(sent.received_messages, 0u);
  EXPECT_EQ(recv.sent_messages, 0u);
}

ZonePlan make_plan(int water) {
  ZonePlan p;
  p.zones.radius = 25.0;
  p.zones.centre = {100, 2000};
  p.zones.peak = {0.9, 0.6};
  p.zones.cells.resize(2);
  p.zones.zone_of.assign(water, -1);
  for (int c = 50; c < 800; ++c) p.zones.cells[0].push_back(c);
  for (int c = 1800; c < 2600; ++c) p.zones.cells[1].push_back(c);
  for (int k = 0; k < 2; ++k) {
    for (int c : p.zones.cells[k]) p.zones.zone_of[c] = k;
  }
  p.zones.priority = {50.0, 40.0};
  p.assignment = {0, 1, 0, 1};
  p.global_max_uncertainty = {12.5, 33.5};
  return p;
}

TEST_F(DdsLoopback, TransientLocalLateJoinerGetsZonePlanAndEarlierSamples) {
  constexpr int kDomain = 102;
  auto server = std::make_unique<Participant>(kDomain, "server");
  Writer<aquafel_idl::ZonePlan> plan_writer(*server);
  Writer<aquafel_idl::Sample> sample_writer(*server);
  const ZonePlan plan = make_plan(6000);
  ASSERT_TRUE(plan_writer.write(to_idl(plan, 40)));
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(sample_writer.write(to_idl(make_sample(i, 4), -1)));

  // The node starts after everything was written.
  Participant node(kDomain, "node-0");
  Reader<aquafel_idl::ZonePlan> plan_reader(node);
  Reader<aquafel_idl::Sample> sample_reader(node);
  std::vector<aquafel_idl::ZonePlan> plans;
  ASSERT_EQ(plan_reader.take_n(plans, 1, kDelivery), 1u);
  EXPECT_EQ(plans[0].tick(), 40);
  const ZonePlan r = from_idl(plans[0]);  // the receiver computes the cells (dds_convert_test)
  EXPECT_EQ(r.zones.centre, plan.zones.centre);
  EXPECT_EQ(r.zones.priority, plan.zones.priority);
  EXPECT_EQ(r.assignment, plan.assignment);
  EXPECT_EQ(r.global_max_uncertainty, plan.global_max_uncertainty);

  std::vector<aquafel_idl::Sample> samples;
  ASSERT_EQ(sample_reader.take_n(samples, 30, kDelivery), 30u);
  for (int i = 0; i < 30; ++i) EXPECT_EQ(samples[i].seq(), static_cast<std::uint64_t>(i));

  // Only one plan (keep-last 1), nothing more arrives.
  EXPECT_FALSE(plan_reader.wait(200ms));
}

TEST_F(DdsLoopback, LargeModelGridArrivesIntactInSmallFragments) {
  constexpr int kDomain = 103;
  TransportOptions t;
  t.max_message_size = 1400;
  Participant node(kDomain, "node-1", t);
  Participant server(kDomain, "server", t);
  Writer<aquafel_idl::ModelGrid> writer(node);
  Reader<aquafel_idl::ModelGrid> reader(server);
  ASSERT_TRUE(writer.wait_for_readers(1, kDiscovery));

  ZoneModel m;
  m.zone = 1;
  for (int i = 0; i < 6000; ++i) {
    m.cells.push_back(i + (i / 60) * 7);
    m.mean.push_back(std::sin(i * 0.003) + 2.0);
    m.stddev.push_back(0.01 + 0.001 * (i % 97));
  }
  const aquafel_idl::ModelGrid w = to_idl(m, ModelEncoding::kFloat32, 3, 500);
  const std::uint32_t size = writer.serialized_size(w);
  EXPECT_GT(size, 48000u);  // 6000 x (4 + 4) bytes of values + runs + header
  EXPECT_LT(size, 50000u);
  ASSERT_TRUE(writer.write(w));
  std::vector<aquafel_idl::ModelGrid> got;
  ASSERT_EQ(reader.take_n(got, 1, kDelivery), 1u);
  EXPECT_TRUE(got[0] == w);  // bit-identical
  const ZoneModel r = from_idl(got[0]);
  EXPECT_EQ(r.cells, m.cells);
  EXPECT_EQ(r.mean.size(), 6000u);
  EXPECT_EQ(server.traffic_report().at("aquafel/model").received_bytes, size);
}

TEST_F(DdsLoopback, TrafficCountersEqualExactSerializedSizes) {
  constexpr int kDomain = 104;
  Participant server(kDomain, "server");
  Participant vehicle(kDomain, "vehicle-0");
  Writer<aquafel_idl::Guidance> guidance_writer(server);
  Reader<aquafel_idl::Guidance> guidance_reader(vehicle);
  Writer<aquafel_idl::VehicleState> state_writer(vehicle);
  Reader<aquafel_idl::VehicleState> state_reader(server);
  ASSERT_TRUE(guidance_writer.wait_for_readers(1, kDiscovery));
  ASSERT_TRUE(state_writer.wait_for_readers(1, kDiscovery));

  // Independent size: serialize with the type support and take the payload length.
  aquafel_idl::GuidancePubSubType gtype;
  std::uint64_t guidance_bytes = 0;
  std::vector<aquafel_idl::Guidance> sent;
  for (int k = 0; k < 5; ++k) {
    Guidance g;
    g.swarm = k - 1;
    g.version = static_cast<std::uint64_t>(k);
    for (int j = 0; j < k * 3; ++j) g.uncertainty_targets.push_back({1.0 * j, 2.0 * j});
    sent.push_back(to_idl(g, k));
    eprosima::fastrtps::rtps::SerializedPayload_t payload(gtype.getSerializedSizeProvider(&sent.back())() + 64);
    ASSERT_TRUE(gtype.serialize(&sent.back(), &payload));
    guidance_bytes += payload.length;
    ASSERT_TRUE(guidance_writer.write(sent.back()));
  }
  aquafel_idl::VehicleStatePubSubType stype;
  std::uint64_t state_bytes = 0;
  for (int v = 0; v < 12; ++v) {
    VehicleState s;
    s.vehicle = v;
    s.tick = 3;
    const auto w = to_idl(s);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(stype.getSerializedSizeProvider(const_cast<aquafel_idl::VehicleState*>(&w))() + 64);
    ASSERT_TRUE(stype.serialize(const_cast<aquafel_idl::VehicleState*>(&w), &payload));
    state_bytes += payload.length;
    ASSERT_TRUE(state_writer.write(w));
  }
  std::vector<aquafel_idl::Guidance> g_got;
  std::vector<aquafel_idl::VehicleState> s_got;
  ASSERT_EQ(guidance_reader.take_n(g_got, 5, kDelivery), 5u);
  ASSERT_EQ(state_reader.take_n(s_got, 12, kDelivery), 12u);
  // One instance per swarm: DDS orders samples within an instance, not across instances (a
  // transient-local sample sent before the reader matched may come after a later live one).
  auto by_swarm = [](const aquafel_idl::Guidance& a, const aquafel_idl::Guidance& b) { return a.swarm() < b.swarm(); };
  std::sort(g_got.begin(), g_got.end(), by_swarm);
  std::sort(sent.begin(), sent.end(), by_swarm);
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(g_got[k] == sent[k]);

  const TrafficReport srv = server.traffic_report();
  const TrafficReport veh = vehicle.traffic_report();
  EXPECT_EQ(srv.at("aquafel/guidance").sent_messages, 5u);
  EXPECT_EQ(srv.at("aquafel/guidance").sent_bytes, guidance_bytes);
  EXPECT_EQ(veh.at("aquafel/guidance").received_messages, 5u);
  EXPECT_EQ(veh.at("aquafel/guidance").received_bytes, guidance_bytes);
  EXPECT_EQ(veh.at("aquafel/vehicle_state").sent_bytes, state_bytes);
  EXPECT_EQ(srv.at("aquafel/vehicle_state").received_bytes, state_bytes);
  EXPECT_EQ(srv.at("aquafel/vehicle_state").received_messages, 12u);
  EXPECT_EQ(srv.total().sent_bytes + veh.total().sent_bytes, guidance_bytes + state_bytes);
  EXPECT_EQ(srv.total().received_bytes + veh.total().received_bytes, guidance_bytes + state_bytes);
  vehicle.traffic().reset();
  EXPECT_TRUE(vehicle.traffic_report().topics.empty());
}

TEST_F(DdsLoopback, UnknownTransportProfileThrowsNamingIt) {
  TransportOptions t;
  t.profile = "carrier-pigeon";
  try {
    Participant p(105, "x", t);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("carrier-pigeon"), std::string::npos) << e.what();
  }
  TransportOptions udp;
  udp.profile = "udp";  // without interfaces / peers: refused, never defaults to every interface
  EXPECT_THROW(Participant(105, "x", udp), std::invalid_argument);
  TransportOptions local;
  local.initial_peers = {"10.0.0.1"};  // localhost profile stays on loopback
  EXPECT_THROW(Participant(105, "x", local), std::invalid_argument);
  EXPECT_THROW(Participant(300, "x"), std::invalid_argument);
}

TEST_F(DdsLoopback, ContentFilterDeliversOnlyTheLearnersSamples) {
  constexpr int kDomain = 106;
  Participant vehicle(kDomain, "vehicle");
  Participant node(kDomain, "node-2");
  Writer<aquafel_idl::Sample> writer(vehicle);
  ReaderOptions o;
  o.filter = "learner = %0";
  o.filter_parameters = {"2"};
  Reader<aquafel_idl::Sample> node_reader(node, o);
  Reader<aquafel_idl::Sample> all_reader(node);
  ASSERT_TRUE(writer.wait_for_readers(2, kDiscovery));
  for (int i = 0; i < 40; ++i) ASSERT_TRUE(writer.write(to_idl(make_sample(i, 4), i % 4 - 1)));  // learners -1..2
  std::vector<aquafel_idl::Sample> all, mine;
  ASSERT_EQ(all_reader.take_n(all, 40, kDelivery), 40u);
  ASSERT_EQ(node_reader.take_n(mine, 10, kDelivery), 10u);
  EXPECT_TRUE(writer.wait_for_acks(5s));
  EXPECT_FALSE(node_reader.wait(200ms));
  for (const auto& s : mine) EXPECT_EQ(s.learner(), 2);
  EXPECT_EQ(node.traffic_report().at("aquafel/sample").received_messages, 50u);
  EXPECT_THROW(Reader<aquafel_idl::Sample>(node, ReaderOptions{"", "nonsense ((", {}}), std::invalid_argument);
}

TEST_F(DdsLoopback, SharedMemoryAndExplicitUdpProfiles) {
  {
    TransportOptions shm;
    shm.profile = "shm";
    Participant a(107, "a", shm);
    Participant b(107, "b", shm);
    Writer<aquafel_idl::Mission> w(a);
    Reader<aquafel_idl::Mission> r(b);
    MissionInfo m;
    m.scenario = "shm";
    m.vehicles = 3;
    ASSERT_TRUE(w.write(to_idl(m)));
    std::vector<aquafel_idl::Mission> got;
    ASSERT_EQ(r.take_n(got, 1, kDelivery), 1u);
    EXPECT_EQ(from_idl(got[0]).scenario, "shm");
  }
  {
    TransportOptions udp;
    udp.profile = "udp";
    udp.interfaces = {"127.0.0.1"};
    udp.initial_peers = {"127.0.0.1"};
    Participant a(108, "a", udp);
    Participant b(108, "b", udp);
    EXPECT_TRUE(a.wait_for_participants(1, kDiscovery));
    EXPECT_EQ(a.discovered_participants(), 1u);
    Writer<aquafel_idl::Command> w(a);
    Reader<aquafel_idl::Command> r(b);
    ASSERT_TRUE(w.wait_for_readers(1, kDiscovery));
    for (int t = 0; t < 50; ++t) {
      Command c;
      c.tick = t;
      c.kind = t % 2 ? CommandKind::kMove : CommandKind::kSample;
      ASSERT_TRUE(w.write(to_idl(c)));
    }
    std::vector<aquafel_idl::Command> got;
    ASSERT_EQ(r.take_n(got, 50, kDelivery), 50u);
    for (int t = 0; t < 50; ++t) EXPECT_EQ(got[t].tick(), t);
  }
}

TEST_F(DdsLoopback, XmlProfileFile) {
  const std::string file = ::testing::TempDir() + "aquafel_dds_loopback_profile.xml";
  {
    std::ofstream out(file);
    out << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>aquafel_lo</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="aquafel_test_lo">
      <rtps>
        <userTransports><transport_id>aquafel_lo</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)";
  }
  TransportOptions xml;
  xml.profile = "xml";
  xml.xml_file = file;
  xml.xml_profile = "aquafel_test_lo";
  Participant a(110, "a", xml);
  Participant b(110, "b", xml);
  Writer<aquafel_idl::Mission> w(a);
  Reader<aquafel_idl::Mission> r(b);
  MissionInfo m;
  m.scenario = "xml";
  ASSERT_TRUE(w.write(to_idl(m)));
  std::vector<aquafel_idl::Mission> got;
  ASSERT_EQ(r.take_n(got, 1, kDelivery), 1u);
  EXPECT_EQ(got[0].scenario(), "xml");
  xml.xml_profile = "no_such_profile";
  EXPECT_THROW(Participant(110, "c", xml), std::runtime_error);
  std::remove(file.c_str());
}

TEST_F(DdsLoopback, EndpointsMayOutliveTheirParticipantHandle) {
  auto p = std::make_unique<Participant>(109, "p");
  auto w = std::make_unique<Writer<aquafel_idl::Status>>(*p);
  auto r = std::make_unique<Reader<aquafel_idl::Status>>(*p);
  Writer<aquafel_idl::Status> second(*p);  // two writers share one topic
  p.reset();
  RoleStatus s;
  s.role = "vehicle";
  s.id = 1;
  EXPECT_TRUE(w->write(to_idl(s)));
  w.reset();
  r.reset();
}

// sensor.payload_bytes: a vehicle's samples carry N further bytes on the wire, the same bytes on
// a resend (a pattern of the sample's identity), and the learner's side reads the sample as ever.
TEST_F(DdsLoopback, SamplesCarryTheScenariosSyntheticPayload) {
  constexpr int kDomain = 111;
  Participant vehicle(kDomain, "vehicle-0");
  Participant server(kDomain, "server");
  PortOptions options;
  options.sample_payload_bytes = 1016;
  DdsPort port(vehicle, {RoleKind::kVehicle, 0}, options);
  Reader<aquafel_idl::Sample> reader(server);
  ASSERT_TRUE(reader.wait_for_writers(1, kDiscovery));
  const Sample s = make_sample(3, 4);
  port.publish(SampleMsg{-1, s});
  port.publish(SampleMsg{-1, s});  // a resend
  port.publish(SampleMsg{-1, make_sample(4, 4)});
  std::vector<aquafel_idl::Sample> got;
  ASSERT_EQ(reader.take_n(got, 3, kDelivery), 3u);
  // Samples of different instances (keys) come in instance order when several are there at
  // once, not in the order written: by sequence number, the resend next to its first sending.
  std::stable_sort(got.begin(), got.end(), [](const auto& a, const auto& b) { return a.seq() < b.seq(); });
  for (const auto& g : got) EXPECT_EQ(g.payload().size(), 1016u);
  EXPECT_EQ(got[0].payload(), got[1].payload());
  EXPECT_NE(got[0].payload(), got[2].payload());
  const auto zeros = std::count(got[0].payload().begin(), got[0].payload().end(), 0);
  EXPECT_LT(zeros, 30) << "not a compressible run of zeros";
  EXPECT_EQ(from_idl(got[0]).value, s.value);
  PortOptions too_big;
  too_big.sample_payload_bytes = kMaxSamplePayload + 1;
  EXPECT_THROW(DdsPort(vehicle, {RoleKind::kVehicle, 1}, too_big), std::invalid_argument);
}

}  // namespace
}  // namespace aquafel::dds
