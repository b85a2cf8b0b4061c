// ROS 2 naming on loopback: plain Fast DDS readers made as ROS 2's rmw_fastrtps makes them
// (ROS 2 topic and type names, no TypeInformation, ROS 2's default QoS, the subscriber's QoS
// from the node's profile ros2/fastdds-localhost.xml) read a vehicle's samples, NavSatFix fixes
// and (keyed, as an rmw_fastrtps with keyed topics reads them) states from the fleet's real
// writers (DdsPort), unsecured and secured (the monitor's identity, as a ROS 2 enclave would
// hold it). Domains 200-202.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <string>
#include <thread>

#include "aquafel/dds/bus.hpp"
#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/dds/fix.hpp"
#include "aquafel/dds/participant.hpp"
#include "aquafel/dds/security.hpp"
#include "aquafel/io/geo.hpp"
#include "aquafel_idl/navsatfixPubSubTypes.h"
#include "aquafel_idl/vehiclePubSubTypes.h"

namespace aquafel::dds {
namespace {
namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr auto kDiscovery = 10s;
constexpr auto kNoMatch = 3s;  // the matching readers of the same test matched well before

/// A ROS 2 message's keys as the reader's type support has them: none (ROS 2 Humble, or a
/// message without @key), or as the IDL (an rmw_fastrtps with keyed topics and the keyed
/// messages of ros2/aquafel_msgs).
enum class Keys { kNone, kAsIdl };

/// A ROS 2 node's reader as rmw_fastrtps (Humble and later) makes it: the generated type under
/// its ROS 2 name, announced without TypeInformation (so matched by type name), in the
/// participant's default subscriber (its partition from the node's XML profile, unless
/// `default_partition`), with ROS 2's default QoS (reliable, volatile, keep-last 10). Its
/// entities go with the participant.
template <class PubSubType, class Msg>
class Ros2Reader {
 public:
  Ros2Reader(const Participant& p, const std::string& topic, const std::string& ros_type, Keys keys = Keys::kNone,
             bool default_partition = false) {
    fdds::DomainParticipant* dp = p.native();
    if (!dp->find_type(ros_type).get()) {
      auto* t = new PubSubType();
      t->setName(ros_type.c_str());
      if (keys == Keys::kNone) t->m_isGetKeyDefined = false;
      t->auto_fill_type_information(false);
      t->auto_fill_type_object(false);
      EXPECT_EQ(fdds::TypeSupport(t).register_type(dp), ReturnCode_t::RETCODE_OK);
    }
    auto* description = dp->lookup_topicdescription(topic);
    fdds::Topic* t = description ? static_cast<fdds::Topic*>(description)
                                 : dp->create_topic(topic, ros_type, fdds::TOPIC_QOS_DEFAULT);
    EXPECT_NE(t, nullptr);
    // rmw_fastrtps: the participant's default subscriber QoS, which the XML profile sets.
    fdds::Subscriber* sub = dp->create_subscriber(default_partition ? fdds::SubscriberQos()
                                                                    : dp->get_default_subscriber_qos());
    EXPECT_NE(sub, nullptr);
    fdds::DataReaderQos rq;
    rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 10;
    reader_ = sub ? sub->create_datareader(t, rq) : nullptr;
    EXPECT_NE(reader_, nullptr);
  }
  /// Waits (bounded) until a writer is matched.
  bool matched(std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    fdds::SubscriptionMatchedStatus s;
    do {
      if (reader_ && reader_->get_subscription_matched_status(s) == ReturnCode_t::RETCODE_OK &&
          s.current_count > 0)
        return true;
      std::this_thread::sleep_for(20ms);
    } while (std::chrono::steady_clock::now() < end);
    return false;
  }
  /// Takes the next valid sample (bounded wait).
  bool take(Msg& out, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    fdds::SampleInfo info;
    while (std::chrono::steady_clock::now() < end) {
      if (reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(0.1)))
        while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK)
          if (info.valid_data) return true;
    }
    return false;
  }

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  fdds::DataReader* reader_ = nullptr;
};

using SampleReader = Ros2Reader<aquafel_idl::SamplePubSubType, aquafel_idl::Sample>;
using StateReader = Ros2Reader<aquafel_idl::VehicleStatePubSubType, aquafel_idl::VehicleState>;
using FixReader = Ros2Reader<sensor_msgs::msg::NavSatFixPubSubType, sensor_msgs::msg::NavSatFix>;
constexpr const char* kSampleType = "aquafel_msgs::msg::dds_::Sample_";
constexpr const char* kStateType = "aquafel_msgs::msg::dds_::VehicleState_";
constexpr const char* kFixType = "sensor_msgs::msg::dds_::NavSatFix_";

TransportOptions ros2_naming() {
  TransportOptions t;
  t.ros2_names = true;
  return t;
}

/// A 10 x 10 lake of 100 m cells whose centre, cell (5, 5), is at (lon, lat) = (-57.35, -25.30).
LakeMap georeferenced_map() {
  LakeMap map(10, 10, std::vector<std::uint8_t>(100, 1), 100.0, "square");
  map.set_georeference(io::georeference(-57.35, -25.30, -500.0, 500.0));
  return map;
}

/// Vehicle `id` publishes a state at the map's centre (its fix) and a sample through its port.
void publish_state_and_sample(DdsPort& port, int id) {
  VehicleState st;
  st.vehicle = id;
  st.tick = 4;
  st.position = {5.0, 5.0};
  port.publish(Message(st));
  Sample s;
  s.vehicle = id;
  s.boot = 1;
  s.seq = 7;
  s.tick = 4;
  s.position = {5.0, 5.0};
  s.value = 0.625;
  port.publish(Message(SampleMsg{-1, s}));
}

void expect_fix_at_centre(const sensor_msgs::msg::NavSatFix& f, int id) {
  EXPECT_EQ(f.header().frame_id(), fix_frame_id(id));
  EXPECT_EQ(f.status().status(), 0);  // STATUS_FIX
  EXPECT_NEAR(f.latitude(), -25.30, 1e-9);
  EXPECT_NEAR(f.longitude(), -57.35, 1e-9);
  EXPECT_GT(f.header().stamp().sec(), 1600000000);  // a Unix time
}

void expect_sample(const aquafel_idl::Sample& s, int id) {
  EXPECT_EQ(s.vehicle(), id);
  EXPECT_EQ(s.seq(), 7u);
  EXPECT_EQ(s.value(), 0.625);
  EXPECT_EQ(s.x(), 5.0);
  EXPECT_EQ(s.learner(), -1);
}

/// Once the readers matched, vehicle 0's port publishes a state and a sample, and they read
/// its fix, its sample and (keyed) its state.
void expect_delivered(DdsPort& port, FixReader& fixes, SampleReader& samples, StateReader& states) {
  ASSERT_TRUE(fixes.matched(kDiscovery));
  ASSERT_TRUE(samples.matched(kDiscovery));
  ASSERT_TRUE(states.matched(kDiscovery));
  publish_state_and_sample(port, 0);
  sensor_msgs::msg::NavSatFix f;
  ASSERT_TRUE(fixes.take(f, 10s));
  expect_fix_at_centre(f, 0);
  aquafel_idl::Sample s;
  ASSERT_TRUE(samples.take(s, 10s));
  expect_sample(s, 0);
  aquafel_idl::VehicleState st;
  ASSERT_TRUE(states.take(st, 10s));
  EXPECT_EQ(st.vehicle(), 0);
  EXPECT_EQ(st.tick(), 4);
  EXPECT_EQ(st.x(), 5.0);
}

/// The participant of a ROS 2 node that loaded ros2/fastdds-localhost.xml (only plain Fast DDS
/// entities on it), with the monitor's identity when `security` is enabled.
Participant ros2_node(int domain, const std::string& name, const SecurityOptions& security = {}) {
  TransportOptions profile;
  profile.profile = "xml";
  profile.xml_file = std::string(AQUAFEL_SOURCE_DIR) + "/ros2/fastdds-localhost.xml";
  profile.xml_profile = "aquafel_localhost";
  return Participant(domain, name, profile, security);
}

TEST(DdsRos2, DefaultNamingIsUnchanged) {
  Participant plain(200, "plain");
  Participant ros(200, "ros", ros2_naming());
  EXPECT_EQ(Writer<aquafel_idl::Sample>(plain).topic_name(), "aquafel/sample");
  EXPECT_EQ(Writer<aquafel_idl::Sample>(ros).topic_name(), "rt/aquafel/sample");
  EXPECT_EQ(Writer<aquafel_idl::Guidance>(ros).topic_name(), "rt/aquafel/guidance");
  // dds: {navsatfix: true} without ROS 2 names: the fix under its plain name.
  EXPECT_EQ(Writer<sensor_msgs::msg::NavSatFix>(plain, WriterOptions{"aquafel/vehicle_0/fix"}).topic_name(),
            "aquafel/vehicle_0/fix");
}

TEST(DdsRos2, ARos2ReaderGetsSamplesFixesAndKeyedStatesFromAVehicle) {
  set_intraprocess_delivery(false);
  const LakeMap map = georeferenced_map();
  Participant vehicle(201, "aquafel-vehicle-0", ros2_naming());
  Participant node = ros2_node(201, "ros2-node");
  SampleReader samples(node, "rt/aquafel/sample", kSampleType);
  FixReader fixes(node, "rt/aquafel/vehicle_0/fix", kFixType);
  StateReader states(node, "rt/aquafel/vehicle_state", kStateType, Keys::kAsIdl);
  // A ROS 2 without keyed topics: its key-less reader never matches a keyed topic.
  Participant humble = ros2_node(201, "ros2-node-humble");
  StateReader keyless_states(humble, "rt/aquafel/vehicle_state", kStateType);
  DdsPort port(vehicle, {RoleKind::kVehicle, 0}, PortOptions{false, &map});
  expect_delivered(port, fixes, samples, states);
  EXPECT_FALSE(keyless_states.matched(kNoMatch));
}

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(DdsRos2, SecuredTheMonitorsEnclaveReadsEveryPartitionAndOnlyTheOwnerWritesItsFix) {
  set_intraprocess_delivery(false);
  const fs::path fleet = fs::temp_directory_path() / ("aquafel-ros2-" + std::to_string(getpid()));
  fs::remove_all(fleet);
  ASSERT_EQ(sh(std::string(AQUAFEL_PKI_EXE) + " init " + fleet.string() +
               " --vehicles 2 --nodes 0 > /dev/null"),
            0);
  const LakeMap map = georeferenced_map();
  {
    Participant vehicle(202, "aquafel-vehicle-0", ros2_naming(),
                        pki_identity(fleet.string(), "vehicle-0"));
    Participant other(202, "aquafel-vehicle-1", ros2_naming(),
                      pki_identity(fleet.string(), "vehicle-1"));
    // The node's profile reads in partition "*": the samples and states in the vehicle's
    // partition, the fix in the default one.
    Participant monitor = ros2_node(202, "ros2-node", pki_identity(fleet.string(), "monitor"));
    ASSERT_TRUE(monitor.secured());
    FixReader fixes(monitor, "rt/aquafel/vehicle_0/fix", kFixType);
    SampleReader samples(monitor, "rt/aquafel/sample", kSampleType);
    StateReader states(monitor, "rt/aquafel/vehicle_state", kStateType, Keys::kAsIdl);
    // Without it (a reader in the default partition) a node reads the fixes only.
    Participant plain(202, "ros2-node-default", {}, pki_identity(fleet.string(), "monitor"));
    SampleReader default_samples(plain, "rt/aquafel/sample", kSampleType, Keys::kNone, true);
    FixReader default_fixes(plain, "rt/aquafel/vehicle_0/fix", kFixType, Keys::kNone, true);
    DdsPort port(vehicle, {RoleKind::kVehicle, 0}, PortOptions{false, &map});
    // Access control: vehicle 1 may write its own fix only.
    EXPECT_THROW(Writer<sensor_msgs::msg::NavSatFix>(other, WriterOptions{"aquafel/vehicle_0/fix"}),
                 std::runtime_error);
    Writer<sensor_msgs::msg::NavSatFix> own(other, WriterOptions{"aquafel/vehicle_1/fix"});
    expect_delivered(port, fixes, samples, states);
    EXPECT_TRUE(default_fixes.matched(kDiscovery));
    EXPECT_FALSE(default_samples.matched(kNoMatch));
  }
  fs::remove_all(fleet);
}

}  // namespace
}  // namespace aquafel::dds
