#pragma once
/// Application-level traffic counters per topic and direction: messages and serialized bytes
/// (the exact CDR payload, encapsulation included, of each sample written or taken). They do not
/// include RTPS headers, discovery, heartbeats/acks or retransmissions (count those on the
/// interface). Thread-safe. Light header.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace aquafel::dds {

struct TrafficEntry {
  std::uint64_t sent_messages = 0;
  std::uint64_t sent_bytes = 0;
  std::uint64_t received_messages = 0;
  std::uint64_t received_bytes = 0;
  TrafficEntry& operator+=(const TrafficEntry& o);
  bool operator==(const TrafficEntry& o) const;
};

/// A snapshot: topic name -> counters.
struct TrafficReport {
  std::map<std::string, TrafficEntry> topics;
  /// A paced participant's transport (TransportOptions::pace_kbps; 0 = not paced): the bytes it
  /// sent to other hosts, the datagram copies a full queue dropped, the handshake copies it
  /// kept from hosts they were not for, and the longest a host's queue was.
  struct Radio {
    double pace_kbps = 0.0;
    std::uint64_t sent_bytes = 0, dropped_datagrams = 0, handshakes_kept_back = 0, max_queued_bytes = 0;
  } radio;
  TrafficEntry total() const;
  /// The entry of a topic, zeros when absent.
  TrafficEntry at(const std::string& topic) const;
  /// One line per topic: "topic sent_messages sent_bytes received_messages received_bytes".
  std::string to_text() const;
  /// CSV with header "topic,sent_messages,sent_bytes,received_messages,received_bytes".
  std::string to_csv() const;
};

class TrafficCounters {
 public:
  void add_sent(const std::string& topic, std::uint64_t bytes);
  void add_received(const std::string& topic, std::uint64_t bytes);
  TrafficReport snapshot() const;
  void reset();

 private:
  mutable std::mutex mutex_;
  std::map<std::string, TrafficEntry> topics_;
};

}  // namespace aquafel::dds
