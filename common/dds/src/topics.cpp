#include "aquafel/dds/topics.hpp"

#include <stdexcept>

namespace aquafel::dds {
namespace {

#define AQUAFEL_DDS_STR(x) #x
#define AQUAFEL_DDS_XSTR(x) AQUAFEL_DDS_STR(x)

// The registry, from the table in topics.hpp (see common/dds/README.md for the reasons of each
// line). Resource limits: 0 = unlimited. Fast DDS defaults (10 instances x 400 samples, 5000
// samples) would make writes fail with more than 10 vehicles / zones, so every keyed topic has
// unlimited instances.
const std::vector<TopicSpec> kTopics = [] {
  using namespace writers;
  return std::vector<TopicSpec>{
#define AQUAFEL_DDS_SPEC(e, ns, type, ros_pkg, name, keyed, ros, rel, dur, his, depth, who)                 \
  TopicSpec{Topic::k##e,   name,           AQUAFEL_DDS_XSTR(ns) "::" #type,                                 \
            #ros_pkg "::msg::dds_::" #type "_", keyed, Exposure::ros, Reliability::rel, Durability::dur, \
            History::his,  depth,          who,                                                             \
            0,             0,              0},
      AQUAFEL_DDS_TOPICS(AQUAFEL_DDS_SPEC)
#undef AQUAFEL_DDS_SPEC
  };
}();

constexpr const char* kIdPlaceholder = "{id}";

/// `name` with "{id}" matching any decimal id in `wire` at the same place.
bool matches(const std::string& pattern, const std::string& wire) {
  const auto at = pattern.find(kIdPlaceholder);
  if (at == std::string::npos) return pattern == wire;
  const std::string head = pattern.substr(0, at), tail = pattern.substr(at + std::string(kIdPlaceholder).size());
  if (wire.size() <= head.size() + tail.size() || wire.compare(0, head.size(), head) != 0 ||
      wire.compare(wire.size() - tail.size(), tail.size(), tail) != 0)
    return false;
  const std::string id = wire.substr(head.size(), wire.size() - head.size() - tail.size());
  return id.find_first_not_of("0123456789") == std::string::npos;
}

}  // namespace

const std::vector<TopicSpec>& all_topics() { return kTopics; }

const TopicSpec& topic_spec(Topic topic) {
  const auto i = static_cast<std::size_t>(topic);
  if (i >= kTopics.size() || kTopics[i].topic != topic) throw std::out_of_range("topic_spec: unknown topic");
  return kTopics[i];
}

bool find_topic(const std::string& name, Topic* out) {
  const std::string prefix = kRos2TopicPrefix;
  const bool ros = name.compare(0, prefix.size(), prefix) == 0;
  for (const auto& t : kTopics) {
    if (matches(t.name, name) || (ros && matches(t.name, name.substr(prefix.size())))) {
      if (out) *out = t.topic;
      return true;
    }
  }
  return false;
}

std::string wire_topic_name(const std::string& name, bool ros2_names, int id) {
  std::string n = name;
  const auto at = n.find(kIdPlaceholder);
  if (at != std::string::npos) {
    if (id < 0) throw std::invalid_argument("topic '" + name + "' needs a vehicle id");
    n.replace(at, std::string(kIdPlaceholder).size(), std::to_string(id));
  }
  return ros2_names ? kRos2TopicPrefix + n : n;
}

std::string wire_type_name(const TopicSpec& spec, bool ros2_names) {
  return ros2_names ? spec.ros_type_name : spec.type_name;
}

bool wire_keyed(const TopicSpec& spec, bool ros2_names) {
  return spec.keyed && !(ros2_names && spec.ros != Exposure::kKeyed);
}

}  // namespace aquafel::dds
