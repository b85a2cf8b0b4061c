#pragma once
/// The transport of a participant on a narrow radio link (TransportOptions::pace_kbps): Fast
/// DDS's UDPv4 under a chaining transport that
///  - keeps what the participant sends to each other host within a rate: every datagram for a
///    host waits in that host's queue (first in, first out), and a thread of its own sends from
///    the queues through its own socket, each at `pace_kbps` on the wire (a token bucket over
///    the datagram with its UDP/IP headers, kBucketBytes deep). On the fleet's star (a vehicle
///    meets the server and its zone's node; docs/architecture.md) a boat's link carries at most
///    two such streams each way, so `pace_kbps` at under half the radio's rate keeps every radio
///    queue from overflowing. No Fast DDS thread waits (they send while holding their locks: a
///    send that waited for the link held up the handshake it belonged to), and nothing is
///    reordered on the way: a full queue drops, and goes on dropping until it has drained (see
///    kQueueBytes). An earlier version dropped whatever was over the rate instead, for the
///    reliable writers to repair. Fast DDS 2.9.1's key exchange did not survive that: crypto
///    tokens that arrive before the handshake's final message are dropped (and acknowledged),
///    and the pair then stays authenticated without keys; a zone node's guidance never reached
///    its boat, even on an unshaped link. Without any pacing Fast DDS bursts a join's discovery
///    data (about 50 KB, secured) at once into the radio's queue, which overflows; every lost IP
///    fragment loses its datagram, and the repairs (each answering a heartbeat that came with the
///    last repair) kept a 64 kbit/s link full for minutes (docs/benchmarks.md, "64 kbit/s
///    vehicle links").
///    Datagrams for this host itself (its interfaces, loopback: a zone node on its boat) go at
///    once;
///  - sends an authentication handshake message only to the host of the participant it is
///    for. Fast DDS 2.9.1 sends each one to every participant it has discovered (its stateless
///    writer has no destination filter): the server's handshake with one newcomer crossed every
///    boat's radio, about 23 KB per join. Who is at which address is learned from what arrives
///    (the RTPS header's GUID prefix by source address); a message goes wherever that is not
///    known yet.
/// Internal to aquafel_dds: Fast DDS headers.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

namespace aquafel::dds::detail {

/// What a radio transport did (shared by the descriptor and the transport it creates).
struct RadioCounters {
  std::atomic<std::uint64_t> sent_bytes{0};         ///< on the wire, headers included
  std::atomic<std::uint64_t> dropped_datagrams{0};  ///< a full queue's (one per destination)
  std::atomic<std::uint64_t> handshakes_kept_back{0};  ///< handshake copies for other hosts' participants
  std::atomic<std::uint64_t> max_queued_bytes{0};   ///< the longest a queue has been
};
/// What may leave for one host at once: one secured handshake message (about 7 KB on the wire);
/// two of them stay within a radio's queue (2 s at 64 kbit/s is 16 KB).
constexpr double kBucketBytes = 8000;
/// A host's queue holds this much (about 4 s at 30 kbit/s). A datagram that does not fit is
/// dropped, and so is every later one for that host until its queue is down to kResumeBytes:
/// nothing overtakes a dropped datagram. A queue of a minute (256 KB) filled with repeats
/// (handshakes, first acknacks, heartbeats), and everything in it came too late.
constexpr std::size_t kQueueBytes = 16 * 1024;
constexpr std::size_t kResumeBytes = 4 * 1024;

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
  ~RadioTransport() override;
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
  struct Datagram {
    std::vector<std::uint8_t> bytes;
    std::uint16_t port = 0;
  };
  struct Queue {
    std::deque<Datagram> datagrams;
    std::size_t bytes = 0;
    bool dropping = false;  ///< since a datagram did not fit, until the queue is down to kResumeBytes
    double tokens = kBucketBytes;
    std::chrono::steady_clock::time_point refilled = std::chrono::steady_clock::now();
  };
  void pace();  ///< the sending thread

  RadioTransportDescriptor descriptor_;
  const double bytes_per_s_;
  int socket_ = -1;
  std::mutex queue_mutex_;
  std::condition_variable queued_;
  bool stopping_ = false;
  std::map<std::uint32_t, Queue> queues_;  ///< by destination IPv4 address
  std::thread pacer_;
  std::mutex hosts_mutex_;
  std::map<std::uint32_t, std::set<Prefix>> heard_;  ///< IPv4 address -> participants heard from it
};

}  // namespace aquafel::dds::detail
