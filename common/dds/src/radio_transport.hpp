#pragma once
/// The transport of a participant on a narrow radio link (TransportOptions::pace_kbps): Fast
/// DDS's UDPv4 under a chaining transport that
///  - keeps what the participant sends to each host within a rate: token buckets per
///    destination address over the bytes on the wire (each datagram with its UDP/IP headers),
///    refilled at `pace_kbps` in all. Control datagrams (up to kControlBytes: heartbeats,
///    acknowledgements) have a quarter of it, kControlBucketBytes deep; the rest is for data,
///    kBucketBytes deep. With one bucket, a reader's first acknowledgements (repeated every 70 ms
///    until the writer answers, by Fast DDS's discovery readers too) drained it as fast as it
///    filled, and the 7 KB handshake reply they waited for never found room. On the fleet's star (a vehicle meets the
///    server and its zone's node; docs/architecture.md) a boat's link carries at most two such
///    streams each way, so `pace_kbps` at under half the radio's rate keeps every radio queue
///    from overflowing. A datagram for which its destination's bucket holds too little is
///    dropped here, whole, as a full radio queue would drop it, and the reliable writers repair
///    it; no Fast DDS thread ever waits (they send while holding their locks: a send that waited
///    for the link held up the handshake it was part of, and the pair never authenticated).
///    Without it Fast DDS bursts a join's discovery data (about 50 KB, secured) at once into the
///    radio's queue, which overflows; every lost IP fragment loses its datagram, and the repairs
///    (each answering a heartbeat that came with the last repair) kept a 64 kbit/s link full for
///    minutes (docs/benchmarks.md, "64 kbit/s vehicle links"). With the bucket shallower than the
///    radio's queue and the rate below the radio's, the radio never drops;
///    Datagrams for this host itself (its interfaces, loopback: a zone node on its boat) do not
///    cross the radio and are not paced;
///  - sends an authentication handshake message only to the host of the participant it is
///    for. Fast DDS 2.9.1 sends each one to every participant it has discovered (its stateless
///    writer has no destination filter): the server's handshake with one newcomer crossed every
///    boat's radio, about 23 KB per join. Who is at which address is learned from what arrives
///    (the RTPS header's GUID prefix by source address); a message goes wherever that is not
///    known yet.
/// Internal to aquafel_dds: Fast DDS headers.
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

namespace aquafel::dds::detail {

/// What a radio transport did (shared by the descriptor and the transport it creates).
struct RadioCounters {
  std::atomic<std::uint64_t> sent_bytes{0};         ///< on the wire, headers included
  std::atomic<std::uint64_t> dropped_datagrams{0};  ///< over the rate (one per destination)
  std::atomic<std::uint64_t> handshakes_kept_back{0};  ///< handshake copies for other hosts' participants
};
/// A bucket's depth: what may leave for one host at once. It holds one secured handshake
/// message (about 7 KB on the wire); two of them stay within a radio's queue (2 s at 64 kbit/s
/// is 16 KB).
constexpr double kBucketBytes = 8000;
constexpr std::uint64_t kControlBytes = 320;  ///< on the wire: a (signed) heartbeat or acknack
constexpr double kControlBucketBytes = 2000;
constexpr double kControlShare = 0.25;

struct RadioTransportDescriptor : eprosima::fastdds::rtps::ChainingTransportDescriptor {
  RadioTransportDescriptor(std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> udp, double kbps);
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;
  double pace_kbps;
  std::set<std::uint32_t> own_addresses;  ///< this host's (the UDP transport's interfaces), not paced
  std::shared_ptr<RadioCounters> counters = std::make_shared<RadioCounters>();
};

/// Bytes a UDPv4 datagram of `payload` bytes takes on an Ethernet-framed link (IP fragments of
/// `mtu` bytes, each with its IP header and frame).
std::uint64_t wire_bytes(std::uint32_t payload, std::uint32_t mtu = 1500);

/// The destination participant of an RTPS message if it is an authentication handshake
/// (a DATA of the participant stateless message writer): the 12-byte GUID prefix; false else.
bool handshake_destination(const std::uint8_t* rtps, std::uint32_t size, std::array<std::uint8_t, 12>& prefix);

class RadioTransport : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  explicit RadioTransport(const RadioTransportDescriptor& d);
  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }
  bool send(eprosima::fastrtps::rtps::SenderResource* low, const eprosima::fastrtps::rtps::octet* buffer,
            std::uint32_t size, eprosima::fastrtps::rtps::LocatorsIterator* begin,
            eprosima::fastrtps::rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override;
  void receive(eprosima::fastdds::rtps::TransportReceiverInterface* next, const eprosima::fastrtps::rtps::octet* buffer,
               std::uint32_t size, const eprosima::fastrtps::rtps::Locator_t& local,
               const eprosima::fastrtps::rtps::Locator_t& remote) override;

 private:
  using Prefix = std::array<std::uint8_t, 12>;
  /// True (and taken from its bucket) when `bytes` may go to `host` now.
  bool take(std::uint32_t host, std::uint64_t bytes);
  struct Bucket {
    double tokens = kBucketBytes, control_tokens = kControlBucketBytes;
    std::chrono::steady_clock::time_point refilled = std::chrono::steady_clock::now();
  };

  RadioTransportDescriptor descriptor_;
  const double bytes_per_s_;
  std::mutex pace_mutex_;
  std::map<std::uint32_t, Bucket> buckets_;  ///< by destination IPv4 address
  std::mutex hosts_mutex_;
  std::map<std::uint32_t, std::set<Prefix>> heard_;  ///< IPv4 address -> participants heard from it
};

}  // namespace aquafel::dds::detail
