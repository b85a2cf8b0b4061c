#pragma once
/// The server as a message-driven role: joins the fleet, runs the mission (lock-step commands
/// with bounded repeats, or real time), detects lost peers, hands a lost zone node's zone over,
/// journals its inputs (restart = replay), and assembles the run's result.
///
/// Decisions of the mission itself (phases, sampling rule, zones, assignment, merge) stay in
/// MissionServer; this class owns the protocol around it.
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <tuple>

#include "aquafel/core/role.hpp"
#include "aquafel/core/run_result.hpp"
#include "aquafel/core/server.hpp"
#include "aquafel/core/zone_node.hpp"

namespace aquafel::codec {
class Writer;
class Reader;
}  // namespace aquafel::codec

namespace aquafel {

struct ServerRoleConfig {
  ProtocolConfig protocol;
  bool lockstep = true;
  /// Real time: guidance is republished at least this often (the vehicles' failsafe).
  double guidance_period_s = 0.25;
  std::uint32_t boot = 1;
};

class ServerRole : public Role {
 public:
  /// `journal` (may be null) holds the inputs of an earlier run of this server: they are
  /// replayed first, so a restarted server resumes where the killed one was.
  ServerRole(const LakeMap& map, const MissionConfig& mission, ServerRoleConfig config,
             Journal* journal = nullptr);

  Address address() const override { return {RoleKind::kServer, 0}; }
  void start(double now, Outbox& out) override;
  void on_message(const Message& m, double now, Outbox& out) override;
  void on_time(double now, Outbox& out) override;
  double wake_at() const override;
  bool finished() const override { return stage_ == Stage::kDone; }
  void stop(double now, Outbox& out) override;
  void on_busy(double seconds) override;
  std::string failure() const override { return failure_; }
  /// Refused messages, and the samples the server and the zones it hosts refused.
  Rejections rejections() const override;

  /// After each completed move (lock-step): the fleet's states (the simulator's checkpoints).
  std::function<void(const std::vector<VehicleState>&)> on_iteration;
  /// Progress and fault lines for the edge's log ("" never).
  std::function<void(const std::string&)> on_log;

  const MissionServer& mission() const { return server_; }
  /// The run's result (valid once finished()).
  const RunResult& result() const { return result_; }
  /// Zone nodes whose zones the server hosts now (lost and not back in time).
  const std::set<int>& hosted_zones() const { return hosted_zones_; }
  bool resumed() const { return replayed_; }
  /// What the command in flight still waits for ("" = nothing in flight).
  std::string waiting_for() const;
  /// Lock-step: how long the commands took to be answered (median, 90th percentile, share
  /// repeated) and which answer came last how often; empty in real time.
  std::string step_summary() const;
  std::int64_t tick() const { return cmd_; }
  /// Every water cell's current estimate, fusing the zone models given (checkpoints).
  std::vector<double> current_mean(const std::vector<ZoneModel>& zone_models) {
    return server_.current_mean(zone_models);
  }

 private:
  enum class Stage { kJoining, kRunning, kShutdown, kDone };
  bool all_said_bye() const;
  struct Peer {
    bool joined = false;
    bool lost = false;
    std::uint32_t boot = 0;
    double last_heard = -kNever;
    bool settled = false;  ///< heard by something other than its Hello since it joined
    /// Known from the journal and not heard since this server's restart: it has the whole join
    /// window (join_s) to rediscover this new participant, as the fleet had at the start.
    bool rejoining = false;
    /// When it last came back after being lost: a command's answer window starts again then
    /// (else a fleet heard but slow to answer would be lost again at once, over and over).
    double back_at = -kNever;
  };
  /// The command in flight and the answers it has so far.
  struct Pending {
    Command cmd;
    bool active = false;
    double next_retry = kNever;
    double period = 0.0;
    double issued = 0.0;
    std::map<int, Sample> samples;      ///< vehicle -> its sample of this tick (server-learned)
    std::map<int, FitReport> reports;   ///< zone -> its node's answer
    std::map<int, VehicleState> states; ///< vehicle -> its state of this tick
    std::map<int, ZoneModel> models;    ///< zone -> its model (FINISH)
    std::map<int, std::int64_t> learned;///< zone -> its node's samples learned (FINISH)
    std::map<int, std::int64_t> refused;///< zone -> its node's samples refused (FINISH)
    std::set<Address> byes;
    const char* last = "";              ///< the kind of answer that arrived last
    Address last_from;                  ///< and who sent it
  };
  std::vector<double> step_s_;          ///< lock-step: each command's issue-to-complete time
  int repeated_steps_ = 0;
  std::pair<double, std::int64_t> slowest_step_{0.0, 0};  ///< (seconds, command)
  std::map<std::string, int> last_answer_;

  void handle(const Message& m, double now, Outbox& out);
  std::vector<Address> missing() const;  ///< peers whose answer the command in flight lacks
  void tick_time(double now, Outbox& out);
  // lock-step
  void issue(Step step, double now, Outbox& out);
  void send_command(double now, Outbox& out);
  bool complete() const;
  void finish_step(double now, Outbox& out);
  void apply_step(const Command& c, const std::vector<Sample>& samples,
                  const std::map<int, FitReport>& reports, const std::vector<VehicleState>& states);
  // real time
  void realtime_sample(const SampleMsg& m, double now, Outbox& out);
  void realtime_fit_report(const FitReport& r);
  void settle_node_count(int zone, std::int64_t total);  ///< a node's running total: count what is new
  void count_node_fits(int zone, long fresh);
  void realtime_time(double now, Outbox& out);
  /// Real time: a FINISH that drains the outboxes (what = 0), then one that collects the models.
  void begin_finish(double now, Outbox& out, std::int64_t what);
  // both
  void hear(const Address& from, double now);
  void check_leases(double now, Outbox& out);
  void declare_lost(const Address& a, Peer& p, double now);
  void host_zone(int zone, double now);
  void take_over_lost_zones(double now);
  void on_hello(const Hello& h, double now, Outbox& out);
  void welcome(const Address& a, Outbox& out);
  void revive(const Address& a, double now, Outbox& out);
  /// Every vehicle is lost, for less than server_gone_s: hold rather than end the mission.
  bool fleet_gone(double now);
  /// The plan, and (`with_data`) the central data set the zone nodes start from.
  void send_plan(Outbox& out, const Address* only = nullptr, bool with_data = true);
  /// Every swarm's guidance, or only `swarms`' (a repeat: the awaited vehicles' swarms).
  void publish_guidance(std::int64_t stamp, Outbox& out, const std::set<int>* swarms = nullptr);
  void accept_sample(const Sample& s, Outbox& out);
  /// Deduplicates on (vehicle, boot, seq); a duplicate is counted and acknowledged again.
  bool first_time(const Sample& s, Outbox& out);
  void learn_hosted(int zone, const Sample& s);
  void start_running(double now, Outbox& out);
  void done(const std::string& failure);
  void log(const std::string& line) const {
    if (on_log) on_log(line);
  }
  bool alive(const Address& a) const;
  bool node_expected(int zone) const;
  /// Real time: the server guides zone `zone` for its node until the node guides its vehicles.
  bool stands_in_for(int zone) const;
  int num_zones() const;
  int route_of(int vehicle) const;  ///< -1 server (central or hosted), k zone node k
  std::vector<VehicleState> fleet_states() const;
  void journal_step(const Command& c, const std::vector<Sample>& samples,
                    const std::map<int, FitReport>& reports, const std::vector<VehicleState>& states);
  void journal_event(char tag, const std::vector<int>& ints);
  void replay();
  /// The switch's facts in the result (exploration model, samples, distances).
  void record_switch();
  /// Real time: no live vehicle has an exploration sample in flight (or answer_s passed).
  bool exploration_drained(double now);
  /// Journal records: the fleet's latest known states (real time).
  void put_known_states(codec::Writer& w) const;
  void journal_states();  ///< a states record of put_known_states (no journal: nothing)
  void replay_known_states(codec::Reader& r);
  void record_event(const PeerEvent& e);
  std::int64_t stamp() { return (std::int64_t(config_.boot) << 24) + ++rt_seq_; }

  const LakeMap* map_;
  MissionConfig mission_;
  ServerRoleConfig config_;
  Journal* journal_;
  MissionServer server_;
  Stage stage_ = Stage::kJoining;
  std::map<Address, Peer> peers_;
  Pending pending_;
  Step step_ = Step::kSample;
  std::int64_t cmd_ = 0;
  double started_ = 0.0;
  std::vector<VehicleState> last_states_;
  std::vector<bool> have_state_;
  std::vector<bool> state_heard_;  ///< a state from the vehicle itself since this server started
  double switch_due_ = kNever;     ///< real time: when the exploration distance was reached
  std::set<int> lost_vehicles_;
  std::set<int> lost_nodes_;
  std::map<int, double> node_lost_at_;
  std::set<int> hosted_zones_;
  std::set<int> standing_in_;  ///< real time: zones the server guides until their node does
  std::map<int, std::unique_ptr<ZoneNode>> hosted_;
  std::set<std::tuple<int, std::uint32_t, std::uint64_t>> seen_;  ///< (vehicle, boot, seq) accepted
  std::vector<Sample> pending_backlog_;  ///< lock-step: samples of other ticks (resent, late)
  RunResult result_;
  std::string failure_;
  bool replayed_ = false;
  bool replaying_ = false;
  bool out_suppressed_ = false;  ///< replay: rebuild commands without sending them
  std::int64_t plan_tick_ = 0;
  /// When this server first had a zone plan (-1 before): zone nodes may start only then (the
  /// runner starts them for the zones that exist), and one not joined join_lease_s later is lost.
  double plan_at_ = -1.0;
  double next_states_journal_ = 0.0;
  // real time
  std::int64_t rt_seq_ = 0;
  double last_guidance_ = -kNever;
  bool guidance_dirty_ = false;
  bool fleet_moving_ = false;  ///< real time: the first guidance went out (every vehicle answered its welcome)
  double plan_resend_ = kNever;
  std::set<Address> plan_acked_;
  double next_wake_ = kNever;
  double shutdown_at_ = 0.0;
  double all_lost_since_ = kNever;
  double fleet_changed_ = -kNever;  ///< last time a vehicle was declared lost or came back
  int node_fits_ = 0;
  std::set<Address> answered_;     ///< peers that answered a lock-step command (joined and ready)
  double running_since_ = kNever;   ///< when the mission started (Stage::kRunning)
  std::map<int, long> node_accepted_;  ///< samples each zone node reported learned
  std::map<int, long> node_refused_;   ///< zone samples each zone node reported refused
  /// Counts a node's refused samples from its running total (FitReport::refused).
  void settle_node_refused(int zone, std::int64_t refused);
};

}  // namespace aquafel
