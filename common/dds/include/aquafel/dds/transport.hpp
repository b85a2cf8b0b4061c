#pragma once
/// Transport profiles of a DDS participant. Every profile keeps discovery and data off the
/// multicast groups Fast DDS uses by default: no default transports, explicit unicast locators,
/// unicast initial peers. Light header: no Fast DDS includes.
#include <cstdint>
#include <string>
#include <vector>

#include "aquafel/dds/topics.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace aquafel::dds {

struct TransportOptions {
  /// "localhost": UDPv4 bound to 127.0.0.1 only, unicast discovery to 127.0.0.1 (default).
  /// "shm":       shared memory only (one host, no sockets at all).
  /// "udp":       UDPv4 on `interfaces` (IPv4 addresses) with unicast discovery to
  ///              `initial_peers` (IPv4 addresses), no multicast: containers / namespaces.
  /// "xml":       the participant QoS of profile `xml_profile` in `xml_file` (the file owns the
  ///              network hygiene then).
  std::string profile = "localhost";
  std::vector<std::string> interfaces;     ///< udp: addresses to bind / announce (required)
  std::vector<std::string> initial_peers;  ///< udp: peers' addresses (required); localhost: 127.x only
  /// Participant ids probed per initial peer (Fast DDS default 4 finds only ids 0-3).
  int max_initial_peers_range = 32;
  /// Largest datagram; bigger samples are split into RTPS fragments repaired one by one, which
  /// survives lossy links (IP fragments of 64 KB datagrams do not).
  std::uint32_t max_message_size = 1400;
  std::uint32_t socket_buffer = 4u << 20;  ///< send and receive socket buffers (bursts of fragments)
  /// Participant announcements (SPDP): a burst of `initial_announcements` every
  /// `initial_announcement_s` at start (fast joining), then one every `announcement_s` to each
  /// known participant. Each secured announcement is about 1 KB per peer, so this period sets
  /// most of an idle host's radio use (docs/benchmarks.md, "Wire economy"). Roles detect lost
  /// peers by their own heartbeats, not by this; the participant lease is a multiple of it.
  double announcement_s = 1.0;
  int initial_announcements = 5;
  double initial_announcement_s = 0.1;
  /// ROS 2 naming (scenario dds.ros2_names, --ros2-names): topics "rt/aquafel/...", types
  /// "aquafel_msgs::msg::dds_::Sample_", ..., so ROS 2 tools see the fleet (common/dds/topics.hpp,
  /// Exposure). Every participant of a fleet must use the same naming, or they do not match.
  bool ros2_names = false;
  /// Reliable writers' heartbeat period while data is unacknowledged, in ms (kHeartbeatPeriod
  /// by default; scenario dds.heartbeat_ms): how soon a lost datagram is noticed and resent.
  /// About the link's round trip on a lossy link; every heartbeat costs a datagram (signed when
  /// secured) to every reader with unacknowledged data.
  int heartbeat_ms = static_cast<int>(kHeartbeatPeriod.count());
  /// A narrow radio link (scenario dds.pace_kbps; 0 = off): everything the participant sends
  /// is paced to this many kbit/s on the wire, and authentication handshake messages go only
  /// to the host they are for (common/dds/src/radio_transport.hpp). Set it below the link's
  /// rate, shared by the participants of a host. udp and localhost profiles only.
  double pace_kbps = 0.0;
  std::string xml_file;     ///< xml profile only
  std::string xml_profile;  ///< xml profile only
};

/// The profile names accepted by TransportOptions::profile.
const std::vector<std::string>& transport_profiles();

/// Problems of the options (unknown profile, missing or non-IPv4 addresses, ...); empty = valid.
std::vector<std::string> validate(const TransportOptions& options);

/// Writes the transport and discovery settings of `options` into `qos` (participant name and
/// timing untouched). Throws std::invalid_argument when validate() finds a problem, naming it.
void apply_transport(const TransportOptions& options, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace aquafel::dds
