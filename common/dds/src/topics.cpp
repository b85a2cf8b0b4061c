#include "aquafel/dds/topics.hpp"

#include <stdexcept>

namespace aquafel::dds {
namespace {

using R = Reliability;
using D = Durability;
using H = History;
constexpr auto kHb = kHeartbeatPeriod;

// The registry (see common/dds/README.md for the reasons of each line). Resource limits:
// 0 = unlimited. Fast DDS defaults (10 instances x 400 samples, 5000 samples) would make writes
// fail with more than 10 vehicles / zones, so every keyed topic has unlimited instances.
// clang-format off
const std::vector<TopicSpec> kTopics = {
  // topic               name                    type                        keyed  reliability    durability          history     depth  max_samples max_inst max_per_inst heartbeat
  {Topic::kMission,      "aquafel/mission",      "aquafel_idl::Mission",      false, R::kReliable,   D::kTransientLocal, H::kKeepLast, 1,   0,          0,       0,           kHb},
  {Topic::kCommand,      "aquafel/command",      "aquafel_idl::Command",      false, R::kReliable,   D::kVolatile,       H::kKeepAll,  1,   0,          0,       0,           kHb},
  {Topic::kVehicleState, "aquafel/vehicle_state","aquafel_idl::VehicleState", true,  R::kReliable,   D::kVolatile,       H::kKeepLast, 4,   0,          0,       0,           kHb},
  {Topic::kSample,       "aquafel/sample",       "aquafel_idl::Sample",       true,  R::kReliable,   D::kTransientLocal, H::kKeepAll,  1,   0,          0,       0,           kHb},
  {Topic::kGuidance,     "aquafel/guidance",     "aquafel_idl::Guidance",     true,  R::kReliable,   D::kTransientLocal, H::kKeepLast, 1,   0,          0,       0,           kHb},
  {Topic::kFitReport,    "aquafel/fit_report",   "aquafel_idl::FitReport",    true,  R::kReliable,   D::kVolatile,       H::kKeepLast, 8,   0,          0,       0,           kHb},
  {Topic::kZonePlan,     "aquafel/zone_plan",    "aquafel_idl::ZonePlan",     false, R::kReliable,   D::kTransientLocal, H::kKeepLast, 1,   0,          0,       0,           kHb},
  {Topic::kModel,        "aquafel/model",        "aquafel_idl::ModelGrid",    true,  R::kReliable,   D::kTransientLocal, H::kKeepLast, 1,   0,          0,       0,           kHb},
  {Topic::kStatus,       "aquafel/status",       "aquafel_idl::Status",       true,  R::kBestEffort, D::kVolatile,       H::kKeepLast, 1,   0,          0,       0,           kHb},
  {Topic::kWaypoint,     "aquafel/waypoint",     "aquafel_idl::Waypoint",     true,  R::kReliable,   D::kVolatile,       H::kKeepLast, 1,   0,          0,       0,           kHb},
  {Topic::kHello,        "aquafel/hello",        "aquafel_idl::Hello",        true,  R::kReliable,   D::kVolatile,       H::kKeepLast, 4,   0,          0,       0,           kHb},
  {Topic::kWelcome,      "aquafel/welcome",      "aquafel_idl::Welcome",      true,  R::kReliable,   D::kVolatile,       H::kKeepLast, 4,   0,          0,       0,           kHb},
  {Topic::kHeartbeat,    "aquafel/heartbeat",    "aquafel_idl::Heartbeat",    true,  R::kBestEffort, D::kVolatile,       H::kKeepLast, 1,   0,          0,       0,           kHb},
  {Topic::kBye,          "aquafel/bye",          "aquafel_idl::Bye",          true,  R::kReliable,   D::kVolatile,       H::kKeepLast, 1,   0,          0,       0,           kHb},
  {Topic::kSampleAck,    "aquafel/sample_ack",   "aquafel_idl::SampleAck",    true,  R::kReliable,   D::kVolatile,       H::kKeepLast, 8,   0,          0,       0,           kHb},
  {Topic::kExploration,  "aquafel/exploration",  "aquafel_idl::ExplorationData", true, R::kReliable, D::kTransientLocal,  H::kKeepLast, 1,   0,          0,       0,           kHb},
};
// clang-format on

}  // namespace

const std::vector<TopicSpec>& all_topics() { return kTopics; }

const TopicSpec& topic_spec(Topic topic) {
  const auto i = static_cast<std::size_t>(topic);
  if (i >= kTopics.size() || kTopics[i].topic != topic) throw std::out_of_range("topic_spec: unknown topic");
  return kTopics[i];
}

bool find_topic(const std::string& name, Topic* out) {
  for (const auto& t : kTopics) {
    if (name == t.name) {
      if (out) *out = t.topic;
      return true;
    }
  }
  return false;
}

}  // namespace aquafel::dds
