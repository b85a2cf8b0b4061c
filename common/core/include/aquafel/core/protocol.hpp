#pragma once
/// The service's protocol: who speaks (Address), what they say (Message) and what a role hands
/// back to its driver (Outbox). Transport-neutral: the in-memory bus passes these as they are,
/// the DDS bus maps each alternative of Message to its typed topic (common/dds).
///
/// Every message is published to everyone (as on a DDS topic); a role ignores what is not for
/// it. Time is in seconds on the role's clock (wall seconds over DDS, virtual seconds on the
/// in-memory bus).
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "aquafel/core/fusion.hpp"
#include "aquafel/core/messages.hpp"

namespace aquafel {

enum class RoleKind : std::uint8_t { kServer, kNode, kVehicle };
const char* to_string(RoleKind r);

/// A role instance: the server (id 0), zone node k, vehicle n.
struct Address {
  RoleKind role = RoleKind::kServer;
  int id = 0;
  bool operator==(const Address& o) const { return role == o.role && id == o.id; }
  bool operator!=(const Address& o) const { return !(*this == o); }
  bool operator<(const Address& o) const { return role != o.role ? role < o.role : id < o.id; }
};
/// "server", "node/2", "vehicle/1".
std::string to_string(const Address& a);
/// Inverse of to_string; false for anything else.
bool parse_address(const std::string& s, Address* out);

enum class CommandKind { kMove, kSample, kSwitch, kFinish, kShutdown };
const char* to_string(CommandKind kind);

/// A lock-step command (server -> all), or, in real time, FINISH / SHUTDOWN. A command is
/// repeated (attempt > 0) until every live peer answered; answers are idempotent per tick.
struct Command {
  std::int64_t tick = 0;
  CommandKind kind = CommandKind::kMove;
  std::vector<int> sample_vehicles;  ///< kSample: who samples
  /// kSwitch: exploration samples of the central data set. kFinish: kCollectModels asks the zone
  /// nodes for their final models; 0 (real time's first FINISH) only drains the vehicles' outboxes.
  std::int64_t count = 0;
  static constexpr std::int64_t kCollectModels = 1;
  int attempt = 0;
  std::vector<int> lost_vehicles;    ///< declared lost: nobody waits for them
  std::vector<int> lost_nodes;       ///< zone nodes lost: their vehicles go on with the last guidance
  std::vector<int> server_zones;     ///< zones whose learner is now the server (node lost)
  /// A repeat (attempt > 0): the only roles that answer again, the ones whose answer is missing
  /// and the members of an awaited node's zone (it waits for their states or samples). With
  /// every vehicle answering every repeat, 32 vehicles' answers congested the link they waited on.
  std::vector<int> awaited_vehicles;
  std::vector<int> awaited_nodes;
};

/// Whether `c` asks `who` to answer again: a first attempt asks everyone.
bool awaits(const Command& c, const Address& who);

/// A role (re)joins: sent at start and repeated until a Welcome for this boot arrives.
struct Hello {
  Address from;
  std::uint32_t boot = 0;
};

/// The server's answer to a Hello: what the role needs to (re)join the running mission.
struct Welcome {
  Address to;
  std::uint32_t boot = 0;       ///< the Hello's boot it answers
  std::uint32_t server_boot = 0;
  std::int64_t tick = 0;        ///< the server's current command
  bool exploiting = false;      ///< a zone plan exists (sent with the Welcome)
  bool has_state = false;       ///< the server knows this vehicle: resume from `state`
  VehicleState state;
  std::vector<int> server_zones;
};

/// Liveliness when a role has nothing else to say. Any message counts as a sign of life.
struct Heartbeat {
  Address from;
  std::uint32_t boot = 0;
};

/// A sample on its way to its learner (-1 the server, k zone node k).
struct SampleMsg {
  int learner = -1;
  Sample sample;
};

/// A learner stored these samples of (vehicle, boot) durably: the vehicle may drop them.
struct SampleAck {
  int learner = -1;
  int vehicle = -1;
  std::uint32_t boot = 0;
  std::vector<std::uint64_t> seqs;
};

/// Guidance of a swarm. `tick` = the command it follows (lock-step) or a publication counter of
/// its learner's boot: ticks order one learner's guidance, not guidance from two learners.
struct GuidanceMsg {
  std::int64_t tick = 0;
  Guidance guidance;
  int learner = -1;        ///< who computed it: -1 the server, k zone node k
  std::uint32_t boot = 0;  ///< that learner's boot
  /// Real time, federated: the server's stand-in for zone node `guidance.swarm` until that node
  /// guides the zone's vehicles (it is the guidance the node starts from). It keeps them going
  /// through the hand-over at the switch and takes nothing over: their samples still go to the node.
  bool interim = false;
};

/// A learner's answer to a lock-step command, and in real time its fits for the vehicles'
/// sampling rule. An empty report with tick 0 is a zone node's hello.
struct FitReportMsg {
  std::int64_t tick = 0;
  FitReport report;
};

struct PlanMsg {
  std::int64_t tick = 0;
  ZonePlan plan;
};

/// The central data set a zone node starts from, in the server's order (sent at the switch).
/// Every node starts from the same set, so the server sends it once for all (zone kEveryZone)
/// and only re-sends it to one node by its zone (a node that joins or restarts later).
struct ExplorationData {
  static constexpr int kEveryZone = -1;
  int zone = kEveryZone;
  std::int64_t tick = 0;
  std::vector<Sample> samples;
};

struct ZoneModelMsg {
  std::int64_t tick = 0;
  ZoneModel model;
  /// The node's samples learned so far (its fit reports' running total): the FINISH answer
  /// settles the server's count when the last fit reports were lost. -1: not said.
  std::int64_t learned = -1;
  std::int64_t refused = -1;  ///< and the zone samples it refused (FitReport::refused); -1: not said
};

/// A role leaves (answer to SHUTDOWN, or on SIGTERM).
struct Bye {
  Address from;
  std::uint32_t boot = 0;
};

using Message = std::variant<Command, Hello, Welcome, Heartbeat, VehicleState, SampleMsg, SampleAck,
                             GuidanceMsg, FitReportMsg, PlanMsg, ExplorationData, ZoneModelMsg, Bye>;
using MessagePtr = std::shared_ptr<const Message>;
/// Short name of a message's alternative ("command", "sample", ...), for logs and counters.
const char* message_name(const Message& m);

/// What a role hands back: messages to publish, in order.
class Outbox {
 public:
  template <class M>
  void send(M&& m) {
    messages_.push_back(std::make_shared<const Message>(std::forward<M>(m)));
  }
  std::vector<MessagePtr>& messages() { return messages_; }
  bool empty() const { return messages_.empty(); }
  void clear() { messages_.clear(); }

 private:
  std::vector<MessagePtr> messages_;
};

/// Timers, retries and leases of the protocol (wall seconds over DDS).
struct ProtocolConfig {
  double heartbeat_s = 0.5;   ///< a silent role sends a Heartbeat this often
  double lease_s = 4.0;       ///< a peer silent this long is lost (detection within 5 s)
  /// A peer heard only by its Hello so far is lost after this much silence instead: its other
  /// endpoints may still be in discovery (Fast DDS repairs lost discovery data at 1 s heartbeats:
  /// at 20 % loss a vehicle's state and heartbeat writers matched the server up to ~6 s after
  /// its hello, and the 4 s lease declared it lost).
  double join_lease_s = 15.0;
  double answer_s = 15.0;     ///< a peer heard but not answering a command this long is lost too
  double retry_s = 0.03;      ///< first repeat of an unanswered command / hello
  double retry_max_s = 0.5;   ///< repeats back off (doubling) up to this period
  /// A vehicle resends a sample its learner has not acknowledged after resend_s; while it has not
  /// heard that learner yet (a zone node still joining), after twice as long each time, up to
  /// resend_max_s. Over DDS every resend is one more sample in the
  /// writer's transient-local history, which a learner that matches late receives in full: a
  /// sample resent every second to a zone node that joined 150 s later over a 64 kbit/s radio
  /// was 150 copies (docs/benchmarks.md, "64 kbit/s vehicle links"). Events that call for a
  /// resend at once (its learner restarted or guides it for the first time, the server took its
  /// zone over, a welcome, the failsafe cleared) resend every held sample and start over.
  double resend_s = 1.0;
  double resend_max_s = 8.0;
  double join_s = 60.0;       ///< the server starts without peers that did not join by then
  double server_gone_s = 60.0;///< vehicles and nodes give up this long after the server went silent
  double node_takeover_s = 8.0;  ///< real time: a lost zone node not back by then: the server takes its zone (lock-step: at once)
  double bye_s = 1.0;         ///< the server waits this long for the Byes after SHUTDOWN
  /// Roles join one at a time, this far apart (0 = all at once): over a narrow radio link the
  /// secured start-ups of many participants at once do not fit (docs/benchmarks.md, "64 kbit/s
  /// vehicle links"). Vehicle k is due k intervals after the start, zone node k k intervals
  /// after the plan; the server's join window (join_s) and a node's join lease (join_lease_s)
  /// run from when it is due.
  double join_interval_s = 0.0;
  /// When vehicle or zone node `k` is due: k join intervals after the start or the plan.
  double due_s(int k) const { return k * join_interval_s; }
  /// Every problem at once; empty when valid.
  std::vector<std::string> validate() const;
};

}  // namespace aquafel
