// The radio transport's pieces that need no sockets: the bytes a datagram takes on the wire,
// and finding the destination of an authentication handshake message in raw RTPS. Plus the
// option checks of a paced participant.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "aquafel/dds/transport.hpp"
#include "radio_transport.hpp"

namespace aquafel::dds {
namespace {

void put16(std::vector<std::uint8_t>& m, std::uint16_t v) {  // little-endian (the E flag is set)
  m.push_back(std::uint8_t(v & 0xff));
  m.push_back(std::uint8_t(v >> 8));
}

/// An RTPS message as Fast DDS sends a handshake: header, INFO_TS, then a DATA of the
/// participant stateless message writer (inline QoS optional) whose ParticipantGenericMessage
/// is addressed to `to`.
std::vector<std::uint8_t> handshake_message(const std::array<std::uint8_t, 12>& to, bool inline_qos,
                                            std::array<std::uint8_t, 4> writer = {0x00, 0x02, 0x01, 0xc3}) {
  std::vector<std::uint8_t> m = {'R', 'T', 'P', 'S', 2, 3, 1, 15};
  for (int i = 0; i < 12; ++i) m.push_back(std::uint8_t(0xa0 + i));  // the sender's prefix
  m.insert(m.end(), {0x09, 0x01});  // INFO_TS, little-endian
  put16(m, 8);
  m.insert(m.end(), 8, 0x11);
  std::vector<std::uint8_t> body = {0, 0};  // extraFlags
  put16(body, 16);                          // octetsToInlineQos
  body.insert(body.end(), {0x00, 0x02, 0x01, 0xc4});  // reader
  body.insert(body.end(), writer.begin(), writer.end());
  body.insert(body.end(), 8, 0x00);  // sequence number
  if (inline_qos) {
    put16(body, 0x0070);  // some parameter, 4 bytes
    put16(body, 4);
    body.insert(body.end(), 4, 0x22);
    put16(body, 0x0001);  // PID_SENTINEL
    put16(body, 0);
  }
  body.insert(body.end(), {0x00, 0x01, 0x00, 0x00});  // encapsulation
  body.insert(body.end(), 48, 0x33);                  // message and related identities
  body.insert(body.end(), to.begin(), to.end());      // destination participant key (prefix)
  body.insert(body.end(), {0x00, 0x00, 0x01, 0xc1});  // (its entity id)
  body.insert(body.end(), 40, 0x44);                  // and the rest of the message
  m.insert(m.end(), {0x15, std::uint8_t(0x01 | 0x04 | (inline_qos ? 0x02 : 0))});  // DATA, E, D (, Q)
  put16(m, std::uint16_t(body.size()));
  m.insert(m.end(), body.begin(), body.end());
  return m;
}

TEST(RadioTransport, FindsTheParticipantAHandshakeMessageIsFor) {
  const std::array<std::uint8_t, 12> to = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  for (bool qos : {false, true}) {
    const auto m = handshake_message(to, qos);
    std::array<std::uint8_t, 12> found{};
    ASSERT_TRUE(detail::handshake_destination(m.data(), std::uint32_t(m.size()), found)) << "inline QoS " << qos;
    EXPECT_EQ(found, to);
    // Cut short anywhere inside the payload: not a handshake we can read, never a read past the end.
    for (std::size_t n : {std::size_t(20), std::size_t(40), m.size() - 60, m.size() - 1})
      EXPECT_FALSE(detail::handshake_destination(m.data(), std::uint32_t(n), found)) << n;
  }
  std::array<std::uint8_t, 12> found{};
  const auto other = handshake_message(to, false, {0x00, 0x00, 0x03, 0xc2});  // SEDP publications
  EXPECT_FALSE(detail::handshake_destination(other.data(), std::uint32_t(other.size()), found));
  const auto unknown = handshake_message({}, false);  // no destination: it goes everywhere
  EXPECT_FALSE(detail::handshake_destination(unknown.data(), std::uint32_t(unknown.size()), found));
  std::vector<std::uint8_t> garbage(200, 0xff);
  EXPECT_FALSE(detail::handshake_destination(garbage.data(), std::uint32_t(garbage.size()), found));
}

TEST(RadioTransport, CountsADatagramWithItsHeadersAndFragments) {
  // 100 bytes of RTPS: UDP 8 + IP 20 + Ethernet 18.
  EXPECT_EQ(detail::wire_bytes(100), 100u + 8 + 20 + 18);
  // 1472 bytes fill one 1500-byte frame; 1473 need two.
  EXPECT_EQ(detail::wire_bytes(1472), 1472u + 8 + 38);
  EXPECT_EQ(detail::wire_bytes(1473), 1473u + 8 + 2 * 38);
  // A secured handshake message, 6872 bytes: five fragments.
  EXPECT_EQ(detail::wire_bytes(6872), 6872u + 8 + 5 * 38);
  EXPECT_GT(detail::kBucketBytes, double(detail::wire_bytes(6872)));  // one always fits
  EXPECT_GT(double(detail::kQueueBytes), 2 * double(detail::wire_bytes(6872)));
}

TEST(RadioTransport, APacedParticipantNeedsARadioHeartbeatAndASocketTransport) {
  TransportOptions o;
  o.pace_kbps = 30;
  o.heartbeat_ms = 20;
  auto problems = validate(o);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("heartbeat_ms of at least 250 ms"), std::string::npos) << problems[0];
  o.heartbeat_ms = 1000;
  EXPECT_TRUE(validate(o).empty());
  o.profile = "shm";
  problems = validate(o);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.back().find("pace_kbps needs the udp or localhost transport"), std::string::npos);
  o.profile = "localhost";
  o.pace_kbps = 2;
  problems = validate(o);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("pace_kbps must be 0 (off) or in 8..1000000"), std::string::npos) << problems[0];
}

}  // namespace
}  // namespace aquafel::dds
