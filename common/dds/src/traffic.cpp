#include "aquafel/dds/traffic.hpp"

#include <sstream>

namespace aquafel::dds {

TrafficEntry& TrafficEntry::operator+=(const TrafficEntry& o) {
  sent_messages += o.sent_messages;
  sent_bytes += o.sent_bytes;
  received_messages += o.received_messages;
  received_bytes += o.received_bytes;
  return *this;
}

bool TrafficEntry::operator==(const TrafficEntry& o) const {
  return sent_messages == o.sent_messages && sent_bytes == o.sent_bytes &&
         received_messages == o.received_messages && received_bytes == o.received_bytes;
}

TrafficEntry TrafficReport::total() const {
  TrafficEntry t;
  for (const auto& [name, e] : topics) t += e;
  return t;
}

TrafficEntry TrafficReport::at(const std::string& topic) const {
  auto it = topics.find(topic);
  return it == topics.end() ? TrafficEntry{} : it->second;
}

std::string TrafficReport::to_text() const {
  std::ostringstream out;
  for (const auto& [name, e] : topics) {
    out << name << ' ' << e.sent_messages << ' ' << e.sent_bytes << ' ' << e.received_messages << ' '
        << e.received_bytes << '\n';
  }
  return out.str();
}

std::string TrafficReport::to_csv() const {
  std::ostringstream out;
  out << "topic,sent_messages,sent_bytes,received_messages,received_bytes\n";
  for (const auto& [name, e] : topics) {
    out << name << ',' << e.sent_messages << ',' << e.sent_bytes << ',' << e.received_messages << ','
        << e.received_bytes << '\n';
  }
  return out.str();
}

void TrafficCounters::add_sent(const std::string& topic, std::uint64_t bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  TrafficEntry& e = topics_[topic];
  ++e.sent_messages;
  e.sent_bytes += bytes;
}

void TrafficCounters::add_received(const std::string& topic, std::uint64_t bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  TrafficEntry& e = topics_[topic];
  ++e.received_messages;
  e.received_bytes += bytes;
}

TrafficReport TrafficCounters::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return TrafficReport{topics_};
}

void TrafficCounters::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  topics_.clear();
}

}  // namespace aquafel::dds
