#pragma once
/// The one registry of the service's topics: name, IDL type and QoS of each. The QoS is given as
/// plain values here (documented in common/dds/README.md) and turned into Fast DDS QoS in the
/// adapter's sources; this header has no Fast DDS includes.
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

/// THE TOPIC TABLE: one line per topic; everything else (the Topic enum, the registry of QoS
/// values, TopicOf<Idl>, the type supports, the TypeObject registration, the ROS 2 names, the
/// permissions aquafel-pki writes) is generated from it. A new topic is one line here (and its
/// struct in an idl/*.idl file). Columns:
///   enumerator  Topic::k<enumerator>
///   ns, type    the generated C++ type ns::type (IDL module ns, struct type)
///   ros_pkg     the ROS 2 package of its ROS type name (ros_pkg::msg::dds_::type_)
///   name        DDS topic name (ROS 2 naming adds "rt/"); "{id}" = the writing vehicle's id
///   keyed       the IDL struct has @key members
///   ros         what ROS 2 can do with it under ros2_names (Exposure)
///   rel dur his depth   QoS (TopicSpec)
///   writers     which roles' identities may write it (WriterRoles flags; aquafel-pki grants them)
// clang-format off
#define AQUAFEL_DDS_TOPICS(X) \
  /* enumerator   ns           type             ros_pkg       name                     keyed  ros          rel        dur              his        depth writers */ \
  X(Mission,      aquafel_idl, Mission,         aquafel_msgs, "aquafel/mission",       false, kEcho,       kReliable, kTransientLocal, kKeepLast, 1,    kS)          \
  X(Command,      aquafel_idl, Command,         aquafel_msgs, "aquafel/command",       false, kEcho,       kReliable, kVolatile,       kKeepAll,  1,    kS)          \
  X(VehicleState, aquafel_idl, VehicleState,    aquafel_msgs, "aquafel/vehicle_state", true,  kKeyed,      kReliable, kVolatile,       kKeepLast, 4,    kV)          \
  X(Sample,       aquafel_idl, Sample,          aquafel_msgs, "aquafel/sample",        true,  kEcho,       kReliable, kTransientLocal, kKeepAll,  1,    kV)          \
  X(Guidance,     aquafel_idl, Guidance,        aquafel_msgs, "aquafel/guidance",      true,  kKeyed,      kReliable, kTransientLocal, kKeepLast, 1,    kS | kN)     \
  X(FitReport,    aquafel_idl, FitReport,       aquafel_msgs, "aquafel/fit_report",    true,  kKeyed,      kReliable, kVolatile,       kKeepLast, 8,    kS | kN)     \
  X(ZonePlan,     aquafel_idl, ZonePlan,        aquafel_msgs, "aquafel/zone_plan",     false, kEcho,       kReliable, kTransientLocal, kKeepLast, 1,    kS)          \
  X(Model,        aquafel_idl, ModelGrid,       aquafel_msgs, "aquafel/model",         true,  kKeyed,      kReliable, kTransientLocal, kKeepLast, 1,    kN)          \
  X(Status,       aquafel_idl, Status,          aquafel_msgs, "aquafel/status",        true,  kKeyed,      kBestEffort, kVolatile,     kKeepLast, 1,    kS | kN | kV) \
  X(Waypoint,     aquafel_idl, Waypoint,        aquafel_msgs, "aquafel/waypoint",      true,  kKeyed,      kReliable, kVolatile,       kKeepLast, 1,    kV)          \
  X(Hello,        aquafel_idl, Hello,           aquafel_msgs, "aquafel/hello",         true,  kKeyed,      kReliable, kVolatile,       kKeepLast, 4,    kN | kV)     \
  X(Welcome,      aquafel_idl, Welcome,         aquafel_msgs, "aquafel/welcome",       true,  kKeyed,      kReliable, kVolatile,       kKeepLast, 4,    kS)          \
  X(Heartbeat,    aquafel_idl, Heartbeat,       aquafel_msgs, "aquafel/heartbeat",     true,  kKeyed,      kBestEffort, kVolatile,     kKeepLast, 1,    kS | kN | kV) \
  X(Bye,          aquafel_idl, Bye,             aquafel_msgs, "aquafel/bye",           true,  kKeyed,      kReliable, kVolatile,       kKeepLast, 1,    kS | kN | kV) \
  X(SampleAck,    aquafel_idl, SampleAck,       aquafel_msgs, "aquafel/sample_ack",    true,  kKeyed,      kReliable, kVolatile,       kKeepLast, 8,    kS | kN)     \
  X(Exploration,  aquafel_idl, ExplorationData, aquafel_msgs, "aquafel/exploration",   true,  kKeyed,      kReliable, kTransientLocal, kKeepLast, 1,    kS)          \
  X(Fix,          sensor_msgs::msg, NavSatFix,  sensor_msgs,  "aquafel/vehicle_{id}/fix", false, kEchoOpen, kReliable, kVolatile,       kKeepLast, 1,    kV)
// clang-format on

#define AQUAFEL_DDS_DECLARE_TYPE(e, ns, type, ...) namespace ns { class type; }
AQUAFEL_DDS_TOPICS(AQUAFEL_DDS_DECLARE_TYPE)
#undef AQUAFEL_DDS_DECLARE_TYPE

namespace aquafel::dds {

enum class Topic {
#define AQUAFEL_DDS_ENUMERATOR(e, ...) k##e,
  AQUAFEL_DDS_TOPICS(AQUAFEL_DDS_ENUMERATOR)
#undef AQUAFEL_DDS_ENUMERATOR
};

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };
enum class History { kKeepLast, kKeepAll };

/// What a ROS 2 node (rmw_fastrtps) can do with a topic when the fleet runs with ROS 2 names
/// (TransportOptions::ros2_names). ROS 2 readers are key-less, and Fast DDS matches a writer
/// and a reader only if both are keyed or both key-less.
enum class Exposure {
  /// It keeps its key (its history is per instance: the server's guidance per swarm, acks per
  /// vehicle, ...). A ROS 2 whose rmw_fastrtps supports keyed topics echoes it with the keyed
  /// message of ros2/aquafel_msgs (msg/<type>.idl, @key as the IDL); an older ROS 2 (key-less
  /// readers only) lists it and does not match it.
  kKeyed,
  /// Key-less under ROS 2 names (unkeyed already, or each writer writes one instance and the
  /// history is the same), so `ros2 topic echo` reads it; written in the identity's partition
  /// when secured (a ROS 2 reader matches it with ros2/fastdds-localhost.xml, whose readers
  /// read in partition "*").
  kEcho,
  /// As kEcho, and written in the default partition even when secured, so a secured ROS 2
  /// monitor (an enclave of the fleet's monitor identity) reads it with or without a profile.
  kEchoOpen,
};

/// Which roles' identities may write a topic (flags; aquafel-pki grants exactly these).
namespace writers {
inline constexpr unsigned kS = 1;  ///< the server
inline constexpr unsigned kN = 2;  ///< zone nodes
inline constexpr unsigned kV = 4;  ///< vehicles
}  // namespace writers

/// QoS of a topic, used by both its writers and its readers (so they always match).
struct TopicSpec {
  Topic topic;
  const char* name;       ///< DDS topic name, e.g. "aquafel/sample" ("{id}": the vehicle's id)
  const char* type_name;  ///< registered IDL type name, e.g. "aquafel_idl::Sample"
  const char* ros_type_name;  ///< its ROS 2 type name, e.g. "aquafel_msgs::msg::dds_::Sample_"
  bool keyed;
  Exposure ros;
  Reliability reliability;
  Durability durability;
  History history;
  int depth;  ///< keep-last depth per instance (ignored for keep-all)
  unsigned writers;  ///< writers::kS | kN | kV
  /// Resource limits; 0 = unlimited (never -1: write() fails with it in Fast DDS 2.9.1).
  int max_samples;
  int max_instances;
  int max_samples_per_instance;
};

/// Participant liveliness: a participant is dropped (and its endpoints unmatched) after this
/// much silence, and at least `kLeaseAnnouncements` announcement periods
/// (TransportOptions::announcement_s), so a few lost announcements never drop a live peer.
inline constexpr std::chrono::milliseconds kParticipantLease{10000};
/// The same for secured participants (see ParticipantCore): longer than any scripted partition.
inline constexpr std::chrono::milliseconds kSecuredParticipantLease{60000};
inline constexpr int kLeaseAnnouncements = 6;
/// Default heartbeat period of reliable writers while a sample is unacknowledged (Fast DDS
/// default 3 s; TransportOptions::heartbeat_ms, scenario dds.heartbeat_ms). A lost datagram is
/// noticed at the next heartbeat, and a lock-step command waits for the slowest of its answers:
/// at 20 % loss, 5 ms gave 25-30 ms per command against 66-72 ms with 20 ms (docs/benchmarks.md).
/// But with DDS Security (every heartbeat signed) 5 ms starved two cores with 17 processes: the
/// 8-ASV lock-step missions took 8-15 s per command and timed out. So 20 ms by default; on a
/// lossy link it should be about the round trip.
inline constexpr std::chrono::milliseconds kHeartbeatPeriod{20};

/// The registry entry of a topic. Throws std::out_of_range for a value outside the enum.
const TopicSpec& topic_spec(Topic topic);
/// All topics, in enum order.
const std::vector<TopicSpec>& all_topics();
inline const char* topic_name(Topic topic) { return topic_spec(topic).name; }
/// The topic of a DDS topic name (either naming; "{id}" topics match any vehicle), or false.
bool find_topic(const std::string& name, Topic* out);

/// ROS 2 names a topic "/aquafel/sample" and puts it on DDS as "rt/aquafel/sample".
inline constexpr const char* kRos2TopicPrefix = "rt/";
/// The DDS name of topic `name` ("{id}" replaced by `id`): as is, or "rt/" + it with ROS 2 names.
std::string wire_topic_name(const std::string& name, bool ros2_names, int id = -1);
/// The DDS type name of the topic's type: the IDL name, or the ROS 2 name with ROS 2 names.
std::string wire_type_name(const TopicSpec& spec, bool ros2_names);
/// The type is keyed on the wire: keyed, unless ROS 2 names make it key-less (Exposure).
bool wire_keyed(const TopicSpec& spec, bool ros2_names);
/// Written in the default partition (a secured ROS 2 reader can match it).
inline bool open_partition(const TopicSpec& spec) { return spec.ros == Exposure::kEchoOpen; }

/// Which topic an IDL type travels on (compile error for a type that is not in the registry).
template <class Idl>
struct TopicOf;
#define AQUAFEL_DDS_TOPIC_OF(e, ns, type, ...) \
  template <>                                 \
  struct TopicOf<ns::type> {                  \
    static constexpr Topic value = Topic::k##e; \
  };
AQUAFEL_DDS_TOPICS(AQUAFEL_DDS_TOPIC_OF)
#undef AQUAFEL_DDS_TOPIC_OF

}  // namespace aquafel::dds
