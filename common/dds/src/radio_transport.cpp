#include "radio_transport.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <vector>

#include <fastdds/rtps/common/LocatorList.hpp>
#include <fastdds/rtps/common/LocatorSelector.hpp>
#include <fastdds/rtps/network/SenderResource.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

namespace aquafel::dds::detail {
namespace frtps = eprosima::fastrtps::rtps;
namespace fdrtps = eprosima::fastdds::rtps;

namespace {
constexpr std::uint8_t kData = 0x15;
constexpr std::array<std::uint8_t, 4> kStatelessWriter{0x00, 0x02, 0x01, 0xc3};  // participant stateless message
constexpr std::size_t kHeader = 20;            // "RTPS", version, vendor, GUID prefix
constexpr std::size_t kIdentity = 16 + 8;      // GUID + sequence number (ParticipantGenericMessage)

std::uint16_t u16(const std::uint8_t* p, bool little) {
  return little ? std::uint16_t(p[0] | (p[1] << 8)) : std::uint16_t((p[0] << 8) | p[1]);
}

std::uint32_t ipv4_of(const frtps::Locator_t& l) {
  return (std::uint32_t(l.address[12]) << 24) | (std::uint32_t(l.address[13]) << 16) |
         (std::uint32_t(l.address[14]) << 8) | std::uint32_t(l.address[15]);
}
}  // namespace

std::uint64_t wire_bytes(std::uint32_t payload, std::uint32_t mtu) {
  constexpr std::uint32_t ip = 20, udp = 8, frame = 14 + 4;  // Ethernet header and FCS
  const std::uint32_t per_fragment = (mtu - ip) / 8 * 8;     // IP fragment data, a multiple of 8
  const std::uint32_t datagram = payload + udp;
  const std::uint32_t fragments = std::max<std::uint32_t>(1, (datagram + per_fragment - 1) / per_fragment);
  return std::uint64_t(datagram) + fragments * (ip + frame);
}

bool handshake_destination(const std::uint8_t* m, std::uint32_t size, std::array<std::uint8_t, 12>& prefix) {
  if (size < kHeader || std::memcmp(m, "RTPS", 4) != 0) return false;
  std::size_t i = kHeader;
  while (i + 4 <= size) {
    const std::uint8_t id = m[i], flags = m[i + 1];
    const bool little = flags & 0x01;
    const std::size_t length = u16(m + i + 2, little);
    const std::size_t body = i + 4, next = body + length;
    if (length == 0 || next > size) return false;  // (0: "to the end", never a handshake's DATA)
    if (id == kData && length >= 20 && std::equal(kStatelessWriter.begin(), kStatelessWriter.end(), m + body + 8)) {
      // extraFlags(2) octetsToInlineQos(2) readerId(4) writerId(4) writerSN(8) [inline QoS] payload
      std::size_t p = body + 4 + u16(m + body + 2, little);
      if (flags & 0x02) {  // inline QoS: a parameter list up to PID_SENTINEL
        for (;;) {
          if (p + 4 > next) return false;
          const std::uint16_t pid = u16(m + p, little), plen = u16(m + p + 2, little);
          p += 4 + plen;
          if (pid == 0x0001) break;
        }
      }
      const std::size_t at = p + 4 + 2 * kIdentity;  // encapsulation, message and related identities
      if (at + 12 > next) return false;
      std::copy(m + at, m + at + 12, prefix.begin());
      return std::any_of(prefix.begin(), prefix.end(), [](std::uint8_t b) { return b != 0; });
    }
    i = next;
  }
  return false;
}

RadioTransportDescriptor::RadioTransportDescriptor(std::shared_ptr<fdrtps::TransportDescriptorInterface> udp,
                                                   double kbps)
    : ChainingTransportDescriptor(udp), pace_kbps(kbps) {
  if (auto v4 = std::dynamic_pointer_cast<fdrtps::UDPv4TransportDescriptor>(udp))
    for (const auto& a : v4->interfaceWhiteList) {
      unsigned b[4];
      char tail;
      if (std::sscanf(a.c_str(), "%u.%u.%u.%u%c", &b[0], &b[1], &b[2], &b[3], &tail) == 4 && b[0] < 256 && b[1] < 256 &&
          b[2] < 256 && b[3] < 256)
        own_addresses.insert((b[0] << 24) | (b[1] << 16) | (b[2] << 8) | b[3]);
    }
}

fdrtps::TransportInterface* RadioTransportDescriptor::create_transport() const { return new RadioTransport(*this); }

RadioTransport::RadioTransport(const RadioTransportDescriptor& d)
    : ChainingTransport(d),
      descriptor_(d),
      bytes_per_s_(d.pace_kbps * 1000.0 / 8.0) {}

bool RadioTransport::take(std::uint32_t host, std::uint64_t bytes) {
  std::lock_guard<std::mutex> lock(pace_mutex_);
  const auto now = std::chrono::steady_clock::now();
  Bucket& b = buckets_[host];
  const double elapsed = std::chrono::duration<double>(now - b.refilled).count();
  b.tokens = std::min(kBucketBytes, b.tokens + elapsed * bytes_per_s_ * (1 - kControlShare));
  b.control_tokens = std::min(kControlBucketBytes, b.control_tokens + elapsed * bytes_per_s_ * kControlShare);
  b.refilled = now;
  double& tokens = bytes <= kControlBytes ? b.control_tokens : b.tokens;
  if (tokens < double(bytes)) {
    ++descriptor_.counters->dropped_datagrams;
    return false;
  }
  tokens -= double(bytes);
  descriptor_.counters->sent_bytes += bytes;
  return true;
}

bool RadioTransport::send(frtps::SenderResource* low, const frtps::octet* buffer, std::uint32_t size,
                          frtps::LocatorsIterator* begin, frtps::LocatorsIterator* end,
                          const std::chrono::steady_clock::time_point& timeout) {
  Prefix for_whom{};
  const bool handshake = handshake_destination(buffer, size, for_whom);
  (void)timeout;  // nothing waits
  const std::uint64_t bytes = wire_bytes(size);
  std::vector<frtps::Locator_t> to;
  for (; *begin != *end; ++(*begin)) {
    const frtps::Locator_t& l = **begin;
    if (handshake && l.kind == LOCATOR_KIND_UDPv4) {
      std::lock_guard<std::mutex> lock(hosts_mutex_);
      auto it = heard_.find(ipv4_of(l));
      if (it != heard_.end() && !it->second.count(for_whom)) {  // that host is someone else
        ++descriptor_.counters->handshakes_kept_back;
        continue;
      }
    }
    const std::uint32_t host = l.kind == LOCATOR_KIND_UDPv4 ? ipv4_of(l) : 0;
    const bool local = (host >> 24) == 127 || descriptor_.own_addresses.count(host);
    if (local || take(host, bytes)) to.push_back(l);  // else dropped, as by a full radio queue
  }
  if (to.empty()) return true;
  fdrtps::Locators first(to.cbegin()), last(to.cend());
  return low->send(buffer, size, &first, &last, timeout);
}

void RadioTransport::receive(fdrtps::TransportReceiverInterface* next, const frtps::octet* buffer, std::uint32_t size,
                             const frtps::Locator_t& local, const frtps::Locator_t& remote) {
  if (size >= kHeader && std::memcmp(buffer, "RTPS", 4) == 0 && remote.kind == LOCATOR_KIND_UDPv4) {
    Prefix from;
    std::copy(buffer + 8, buffer + kHeader, from.begin());
    std::lock_guard<std::mutex> lock(hosts_mutex_);
    heard_[ipv4_of(remote)].insert(from);
  }
  next->OnDataReceived(buffer, size, local, remote);
}

}  // namespace aquafel::dds::detail
