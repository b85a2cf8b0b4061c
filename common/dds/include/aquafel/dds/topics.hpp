#pragma once
/// The one registry of the service's topics: name, IDL type and QoS of each. The QoS is given as
/// plain values here (documented in common/dds/README.md) and turned into Fast DDS QoS in the
/// adapter's sources; this header has no Fast DDS includes.
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace aquafel_idl {
class Mission;
class Command;
class VehicleState;
class Sample;
class Guidance;
class FitReport;
class ZonePlan;
class ModelGrid;
class Status;
class Waypoint;
class Hello;
class Welcome;
class Heartbeat;
class Bye;
class SampleAck;
class ExplorationData;
}  // namespace aquafel_idl

namespace aquafel::dds {

enum class Topic {
  kMission,
  kCommand,
  kVehicleState,
  kSample,
  kGuidance,
  kFitReport,
  kZonePlan,
  kModel,
  kStatus,
  kWaypoint,
  kHello,
  kWelcome,
  kHeartbeat,
  kBye,
  kSampleAck,
  kExploration,
};

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };
enum class History { kKeepLast, kKeepAll };

/// QoS of a topic, used by both its writers and its readers (so they always match).
struct TopicSpec {
  Topic topic;
  const char* name;       ///< DDS topic name, e.g. "aquafel/sample"
  const char* type_name;  ///< registered IDL type name, e.g. "aquafel_idl::Sample"
  bool keyed;
  Reliability reliability;
  Durability durability;
  History history;
  int depth;  ///< keep-last depth per instance (ignored for keep-all)
  /// Resource limits; 0 = unlimited (never -1: write() fails with it in Fast DDS 2.9.1).
  int max_samples;
  int max_instances;
  int max_samples_per_instance;
  /// Reliable writers' heartbeat period: how fast lost data is noticed and repaired.
  std::chrono::milliseconds heartbeat_period;
};

/// Participant liveliness: a participant is dropped (and its endpoints unmatched) after this
/// much silence, and at least `kLeaseAnnouncements` announcement periods
/// (TransportOptions::announcement_s), so a few lost announcements never drop a live peer.
inline constexpr std::chrono::milliseconds kParticipantLease{10000};
/// The same for secured participants (see ParticipantCore): longer than any scripted partition.
inline constexpr std::chrono::milliseconds kSecuredParticipantLease{60000};
inline constexpr int kLeaseAnnouncements = 6;
/// Heartbeat period of reliable writers while a sample is unacknowledged (Fast DDS default 3 s).
/// A lost datagram is noticed at the next heartbeat, and a lock-step command waits for the
/// slowest of its answers: at 20 % loss, 5 ms gave 25-30 ms per command against 66-72 ms with
/// 20 ms (docs/benchmarks.md). But with DDS Security (every heartbeat signed) 5 ms starved two
/// cores with 17 processes: the 8-ASV lock-step missions took 8-15 s per command and timed out.
/// So 20 ms. On a radio link it should be about the round trip: the radio budget work (issue 10)
/// makes it a per-link setting.
inline constexpr std::chrono::milliseconds kHeartbeatPeriod{20};

/// The registry entry of a topic. Throws std::out_of_range for a value outside the enum.
const TopicSpec& topic_spec(Topic topic);
/// All topics, in enum order.
const std::vector<TopicSpec>& all_topics();
inline const char* topic_name(Topic topic) { return topic_spec(topic).name; }
/// The topic of a DDS topic name, or false.
bool find_topic(const std::string& name, Topic* out);

/// Which topic an IDL type travels on (compile error for a type that is not in the registry).
template <class Idl>
struct TopicOf;
template <> struct TopicOf<aquafel_idl::Mission> { static constexpr Topic value = Topic::kMission; };
template <> struct TopicOf<aquafel_idl::Command> { static constexpr Topic value = Topic::kCommand; };
template <> struct TopicOf<aquafel_idl::VehicleState> { static constexpr Topic value = Topic::kVehicleState; };
template <> struct TopicOf<aquafel_idl::Sample> { static constexpr Topic value = Topic::kSample; };
template <> struct TopicOf<aquafel_idl::Guidance> { static constexpr Topic value = Topic::kGuidance; };
template <> struct TopicOf<aquafel_idl::FitReport> { static constexpr Topic value = Topic::kFitReport; };
template <> struct TopicOf<aquafel_idl::ZonePlan> { static constexpr Topic value = Topic::kZonePlan; };
template <> struct TopicOf<aquafel_idl::ModelGrid> { static constexpr Topic value = Topic::kModel; };
template <> struct TopicOf<aquafel_idl::Status> { static constexpr Topic value = Topic::kStatus; };
template <> struct TopicOf<aquafel_idl::Waypoint> { static constexpr Topic value = Topic::kWaypoint; };
template <> struct TopicOf<aquafel_idl::Hello> { static constexpr Topic value = Topic::kHello; };
template <> struct TopicOf<aquafel_idl::Welcome> { static constexpr Topic value = Topic::kWelcome; };
template <> struct TopicOf<aquafel_idl::Heartbeat> { static constexpr Topic value = Topic::kHeartbeat; };
template <> struct TopicOf<aquafel_idl::Bye> { static constexpr Topic value = Topic::kBye; };
template <> struct TopicOf<aquafel_idl::SampleAck> { static constexpr Topic value = Topic::kSampleAck; };
template <> struct TopicOf<aquafel_idl::ExplorationData> { static constexpr Topic value = Topic::kExploration; };

}  // namespace aquafel::dds
