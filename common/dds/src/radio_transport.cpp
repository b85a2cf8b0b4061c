#include "radio_transport.hpp"

#include <algorithm>
#include <array>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <fastdds/rtps/common/LocatorList.hpp>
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
    : ChainingTransport(d), descriptor_(d), bytes_per_s_(d.pace_kbps * 1000.0 / 8.0) {
  socket_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (socket_ < 0) throw std::runtime_error(std::string("radio transport: socket: ") + std::strerror(errno));
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = 0;
  local.sin_addr.s_addr = htonl(descriptor_.own_addresses.empty() ? INADDR_ANY : *descriptor_.own_addresses.begin());
  const int buffer = int(2 * kQueueBytes);
  ::setsockopt(socket_, SOL_SOCKET, SO_SNDBUF, &buffer, sizeof buffer);
  if (::bind(socket_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const std::string e = std::strerror(errno);
    ::close(socket_);
    throw std::runtime_error("radio transport: bind: " + e);
  }
  pacer_ = std::thread([this] { pace(); });
}

RadioTransport::~RadioTransport() {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stopping_ = true;
  }
  queued_.notify_all();
  if (pacer_.joinable()) pacer_.join();
  if (socket_ >= 0) ::close(socket_);
}

void RadioTransport::pace() {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  while (!stopping_) {
    const auto now = std::chrono::steady_clock::now();
    auto wake = now + std::chrono::seconds(1);
    bool sent = false;
    for (auto& [host, q] : queues_) {
      q.tokens = std::min(kBucketBytes,
                          q.tokens + std::chrono::duration<double>(now - q.refilled).count() * bytes_per_s_);
      q.refilled = now;
      if (q.datagrams.empty()) continue;
      const double need = double(wire_bytes(std::uint32_t(q.datagrams.front().bytes.size())));
      if (q.tokens < need) {
        wake = std::min(wake, now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>((need - q.tokens) / bytes_per_s_)));
        continue;
      }
      Datagram d = std::move(q.datagrams.front());
      q.datagrams.pop_front();
      q.bytes -= d.bytes.size();
      q.tokens -= need;
      sockaddr_in to{};
      to.sin_family = AF_INET;
      to.sin_port = htons(d.port);
      to.sin_addr.s_addr = htonl(host);
      lock.unlock();  // the send, without holding up Fast DDS's threads that queue
      ::sendto(socket_, d.bytes.data(), d.bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
      descriptor_.counters->sent_bytes += std::uint64_t(need);
      lock.lock();
      sent = true;
      break;  // the map may have changed: start over (every queue gets its turn by its bucket)
    }
    if (!sent) queued_.wait_until(lock, wake);
  }
}

bool RadioTransport::send(frtps::SenderResource* low, const frtps::octet* buffer, std::uint32_t size,
                          frtps::LocatorsIterator* begin, frtps::LocatorsIterator* end,
                          const std::chrono::steady_clock::time_point& timeout) {
  Prefix for_whom{};
  const bool handshake = handshake_destination(buffer, size, for_whom);
  std::vector<frtps::Locator_t> now;  // this host's own: at once
  bool queued = false;
  for (; *begin != *end; ++(*begin)) {
    const frtps::Locator_t& l = **begin;
    if (l.kind != LOCATOR_KIND_UDPv4) {
      now.push_back(l);
      continue;
    }
    const std::uint32_t host = ipv4_of(l);
    if ((host >> 24) == 127 || descriptor_.own_addresses.count(host)) {
      now.push_back(l);
      continue;
    }
    if (handshake) {
      std::lock_guard<std::mutex> lock(hosts_mutex_);
      auto it = heard_.find(host);
      if (it != heard_.end() && !it->second.count(for_whom)) {  // that host is someone else
        ++descriptor_.counters->handshakes_kept_back;
        continue;
      }
    }
    std::lock_guard<std::mutex> lock(queue_mutex_);
    Queue& q = queues_[host];
    if (q.dropping && q.bytes <= kResumeBytes) q.dropping = false;
    if (q.dropping || q.bytes + size > kQueueBytes) {
      q.dropping = true;
      ++descriptor_.counters->dropped_datagrams;
      continue;
    }
    q.datagrams.push_back(Datagram{std::vector<std::uint8_t>(buffer, buffer + size), std::uint16_t(l.port)});
    q.bytes += size;
    if (q.bytes > descriptor_.counters->max_queued_bytes) descriptor_.counters->max_queued_bytes = q.bytes;
    queued = true;
  }
  if (queued) queued_.notify_one();
  if (now.empty()) return true;
  fdrtps::Locators first(now.cbegin()), last(now.cend());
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
