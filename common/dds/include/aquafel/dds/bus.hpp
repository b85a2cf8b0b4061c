#pragma once
/// The DDS bus: one role's Port (aquafel/core/bus.hpp) over the typed topics of the registry.
/// Each message alternative travels on its own topic; the port writes what its role sends and
/// reads what its role listens to (samples through the content filter of their learner), and
/// hands every message it reads to the role in arrival order. It decides nothing.
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>

#include "aquafel/core/bus.hpp"
#include "aquafel/core/map.hpp"
#include "aquafel/dds/participant.hpp"

namespace aquafel::dds {

/// A zone model travels in the coding its zone node applied (ZoneModel::coding, from
/// MissionConfig::model_coding).
struct PortOptions {
  /// Zone nodes start with the plan (scenario topology.nodes at-plan): a secured server or
  /// vehicle announces itself while they come up (see DdsPort::Impl::plan_seen).
  bool announce_on_plan = false;
  /// A vehicle publishes a NavSatFix of each state it publishes on "aquafel/vehicle_N/fix"
  /// (scenario dds.navsatfix), positioned with this map's georeference (dds/fix.hpp); null =
  /// no fix topic. The map must outlive the port.
  const LakeMap* fix_map = nullptr;
  /// Bytes of further sensor data each published sample carries (scenario sensor.payload_bytes,
  /// at most kMaxSamplePayload): a synthetic record, for measuring richer samples on the wire.
  std::size_t sample_payload_bytes = 0;
  /// Zone node k starts k of these after the plan (scenario protocol.join_interval_s): the
  /// announcements for it are due then.
  double join_interval_s = 0.0;
  /// Vehicles in the mission: with a join interval the server announces itself as each is due.
  int fleet = 0;
};
constexpr std::size_t kMaxSamplePayload = 4096;  ///< the IDL bound of Sample.payload

class DdsPort : public Port {
 public:
  DdsPort(const Participant& participant, const Address& self, PortOptions options = {});
  ~DdsPort() override;
  DdsPort(const DdsPort&) = delete;
  DdsPort& operator=(const DdsPort&) = delete;

  /// Seconds: monotonic, reading as Unix time (the Unix time at construction + steady elapsed).
  double now() override;
  void publish(const Message& m) override;
  bool receive(double deadline, Message& out) override;
  /// With the writer's identity when the participant is secured (its partition; see Origin).
  bool receive(double deadline, Message& out, Origin& origin) override;

  /// Edge fault injection (tests): outgoing messages for which this returns true are not sent.
  std::function<bool(const Message&)> drop_outgoing;
  /// Received messages that did not convert (malformed), and writes Fast DDS refused.
  long malformed() const;
  long refused() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aquafel::dds
