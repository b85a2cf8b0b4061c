#pragma once
/// A zone node as a message-driven role: joins, receives its zone's plan and the central data
/// set at the switch, learns its vehicles' samples (acknowledging them once journaled), guides
/// its sub-swarm, and sends its zone model at FINISH. A restarted node rebuilds from its journal.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <tuple>

#include "aquafel/core/role.hpp"
#include "aquafel/core/server_link.hpp"
#include "aquafel/core/zone_node.hpp"

namespace aquafel {

struct NodeRoleConfig {
  ProtocolConfig protocol;
  bool lockstep = true;
  double guidance_period_s = 0.25;  ///< real time: guidance republished at least this often
  std::uint32_t boot = 1;
};

class NodeRole : public Role {
 public:
  NodeRole(const LakeMap& map, const MissionConfig& mission, int zone, NodeRoleConfig config,
           Journal* journal = nullptr);

  Address address() const override { return {RoleKind::kNode, zone_}; }
  void start(double now, Outbox& out) override;
  void on_message(const Message& m, double now, Outbox& out) override;
  void on_time(double now, Outbox& out) override;
  double wake_at() const override { return finished() ? kNever : next_wake_; }
  bool finished() const override { return finished_; }
  void stop(double now, Outbox& out) override;
  void on_busy(double seconds) override;
  std::string failure() const override { return failure_; }
  Rejections rejections() const override {
    Rejections r = refused_;
    merge_into(r, node_.rejections());
    return r;
  }

  std::function<void(const std::string&)> on_log;
  const ZoneNode& node() const { return node_; }
  /// The zone model now (checkpoints; FINISH sends the same).
  ZoneModel model() { return node_.model(mission_.zone_models_whole_lake); }
  bool active() const { return active_; }
  long duplicates() const { return duplicates_; }

 private:
  void activate(const ZonePlan& plan, const ExplorationData& data, double now);
  void try_answer(double now, Outbox& out);
  void answer(std::int64_t tick, const FitReport& r, Outbox& out);
  void send_model(const Command& c, Outbox& out);
  void learn(const Sample& s, Outbox& out);
  void realtime_time(double now, Outbox& out);
  void journal(char tag, const Sample* s);
  void log(const std::string& l) const {
    if (on_log) on_log(l);
  }

  const LakeMap* map_;
  MissionConfig mission_;
  int zone_;
  NodeRoleConfig config_;
  Journal* journal_;
  ZoneNode node_;
  bool active_ = false;
  bool idle_ = false;  ///< the plan has no zone for this node
  bool finished_ = false;
  std::string failure_;
  ServerLink link_;
  double next_wake_ = 0.0;
  std::optional<PlanMsg> plan_;
  std::optional<ExplorationData> data_;
  std::optional<Command> cmd_;              ///< the latest command
  bool model_sent_ = false;  ///< its zone model answered FINISH: nothing left to send
  std::int64_t answered_ = -1;              ///< tick of the last answered command
  FitReport last_report_;
  std::vector<VehicleState> states_;        ///< latest state per vehicle
  std::map<std::int64_t, std::set<int>> states_at_;  ///< tick -> vehicles whose state of it arrived
  std::vector<Sample> mine_;                ///< zone samples not learned yet
  std::set<std::tuple<int, std::uint32_t, std::uint64_t>> seen_;
  long duplicates_ = 0;
  std::int64_t refused_samples_ = 0;  ///< zone samples refused (FitReport::refused), journal included
  std::vector<std::string> replay_;         ///< journal records, applied at activation
  std::set<std::pair<int, std::int64_t>> learned_;  ///< (vehicle, tick) learned
  std::map<std::int64_t, FitReport> reports_;       ///< lock-step: the report of each sampling tick
  // real time
  std::int64_t rt_seq_ = 0;
  double last_guidance_ = -kNever;
  std::uint64_t published_version_ = 0;
  bool changed_ = false;
  std::int64_t stamp() { return (std::int64_t(config_.boot) << 24) + ++rt_seq_; }
};

}  // namespace aquafel
