#pragma once
/// A vehicle as a message-driven role: joins (and rejoins after a restart, resuming the
/// server's record of it), answers lock-step commands idempotently, or in real time steps on its
/// own clock; keeps every sample in an outbox until its learner acknowledges it, resends on
/// learner restarts and take-overs, and holds position when guidance is stale.
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "aquafel/core/role.hpp"
#include "aquafel/core/server_link.hpp"
#include "aquafel/core/vehicle_agent.hpp"
#include "aquafel/core/watchdog.hpp"

namespace aquafel {

/// The boat's own I/O in real time (GPS, autopilot): injected by the edge.
class VehicleIo {
 public:
  virtual ~VehicleIo() = default;
  /// True when positions come from the boat (GPS) instead of the simulated kinematics.
  virtual bool has_position_source() const { return false; }
  /// A new position fix (cells), if one arrived.
  virtual std::optional<Vec2> poll_position() { return std::nullopt; }
  /// The next waypoint for the autopilot (cells); `hold` = keep station.
  virtual void waypoint(Vec2 cells, bool hold) { (void)cells, (void)hold; }
  /// The mission clock (s) before each real-time step (a replayed sensor reads by it).
  virtual void mission_time(double s) { (void)s; }
};

struct VehicleRoleConfig {
  ProtocolConfig protocol;
  bool lockstep = true;
  double time_scale = 1.0;         ///< real time: mission seconds per wall second
  double speed_mps = 2.0;          ///< real time: boat speed
  double cell_size_m = 100.0;
  double guidance_timeout_s = 30;  ///< real time, mission s: older guidance -> hold position
  double hold_sample_s = 10.0;     ///< real time, mission s: sampling period while holding
  std::size_t outbox_limit = 20000;///< samples kept for resending; when full, sampling pauses
  double length_scale = 1.0;       ///< real time: the sampling rule's length-scale before a fit
  double lambda = 0.375;
  bool zone_memory = true;
  /// Real time: a vehicle whose swarm steps, with fresh guidance, moved it less than stall_cells in
  /// stall_steps steps is done where it is. All its attractors (its own best, the zone's best,
  /// the zone's maximum) are where it is, often pinned against the shore by a peak there, and it
  /// would never spend its budget: the mission waited for it forever. Lock-step ends on the
  /// leader's distance and never waits for it. 0 steps: never.
  int stall_steps = 40;
  double stall_cells = 1.0;
  std::uint32_t boot = 1;
};

class VehicleRole : public Role {
 public:
  /// `journal` (may be null) is the durable outbox: every sample taken is appended before it is
  /// sent, and every acknowledgement after it arrives; a restarted vehicle resends what an
  /// earlier boot took and no learner acknowledged (learners deduplicate).
  VehicleRole(int id, std::unique_ptr<VehicleAgent> agent, int fleet, bool federated,
              VehicleRoleConfig config, VehicleIo* io = nullptr, Journal* journal = nullptr);

  /// A sample held in a durable outbox, and the learner it was last sent to.
  struct Held {
    Sample sample;
    int learner = -1;
  };
  using HeldSamples = std::map<std::pair<std::uint32_t, std::uint64_t>, Held>;  ///< (boot, seq) ->
  /// What a vehicle's journal holds unacknowledged: the samples a vehicle that ended without
  /// delivering them (killed, not restarted) still keeps for its next boot. `every` (optional)
  /// sees every sample the journal recorded, acknowledged or not; `clock_origin` (optional)
  /// gets the real-time mission clock's origin a boot journaled, if any.
  static HeldSamples held_in(const Journal& journal, const std::function<void(const Sample&)>& every = {},
                             std::optional<double>* clock_origin = nullptr);

  Address address() const override { return {RoleKind::kVehicle, id_}; }
  void start(double now, Outbox& out) override;
  void on_message(const Message& m, double now, Outbox& out) override;
  void on_time(double now, Outbox& out) override;
  double wake_at() const override { return finished_ ? kNever : next_wake_; }
  bool finished() const override { return finished_; }
  void stop(double now, Outbox& out) override;
  void on_busy(double seconds) override;
  std::string failure() const override { return failure_; }

  /// Every sample taken, with the mission time and whether the vehicle was holding (the
  /// onboard store).
  std::function<void(const Sample&, double mission_s, bool holding)> on_sample_taken;
  std::function<void(const std::string&)> on_log;
  /// At start, each sample of the durable outbox (an earlier boot took it): the sample store
  /// records it if the crash came before it did.
  std::function<void(const Sample&)> on_sample_recovered;
  /// Real time: the failsafe started holding (true) or guidance came back (false), at `now`.
  std::function<void(bool holding, double now)> on_failsafe;

  const VehicleAgent& agent() const { return *agent_; }
  long taken() const { return taken_; }
  std::size_t unacknowledged() const { return outbox_.size(); }
  int failsafe_trips() const { return watchdog_.trips(); }

 private:
  struct Pending {
    Sample sample;
    int learner = -1;
    double sent = 0.0;
    double wait = 0.0;  ///< resent when unacknowledged this long (backs off: ProtocolConfig::resend_s)
  };
  int swarm() const;
  int learner() const;  ///< where this vehicle's samples go now
  void take_and_send(std::int64_t tick, double now, Outbox& out);
  void send_state(Outbox& out);
  void resend(double now, Outbox& out, bool all);
  void lockstep_answer(double now, Outbox& out);
  void answer_finish(Outbox& out);
  void realtime_time(double now, Outbox& out);
  const Guidance* guidance_at_least(std::int64_t tick) const;
  /// Zone `zone`'s node has guided this vehicle (its guidance replaced any interim one).
  bool node_guides(int zone) const;
  /// This vehicle has heard from `learner` (-1: welcomed by the server; k: zone k's node guides it).
  bool learner_heard(int learner) const;
  /// Real time, federated exploitation: its zone's node has not guided it yet.
  bool awaiting_learner() const;
  void on_guidance(const GuidanceMsg& g, double now, Outbox& out);
  /// The server learns these zones now (their nodes were lost): this vehicle's zone's samples
  /// go to the server, which has none of them.
  void set_server_zones(const std::set<int>& zones, double now, Outbox& out);
  int learner_of(const Pending& p) const;  ///< where a held sample goes now (the server after a take-over)
  void log(const std::string& l) const {
    if (on_log) on_log(l);
  }

  int id_;
  std::unique_ptr<VehicleAgent> agent_;
  int fleet_;
  bool federated_;
  VehicleRoleConfig config_;
  VehicleIo* io_;
  bool finished_ = false;
  std::string failure_;
  bool started_ = false;   ///< real time: the mission clock runs
  ServerLink link_;
  double next_wake_ = 0.0;
  std::optional<ZonePlan> plan_;
  std::int64_t plan_tick_ = -1;
  bool exploiting_ = false;
  bool welcome_exploiting_ = false;  ///< the server's welcome said a plan is in force
  std::set<int> server_zones_;
  std::set<int> lost_nodes_;
  std::map<int, std::uint32_t> learner_boot_;          ///< zone node -> boot last seen
  std::map<int, std::pair<std::int64_t, Guidance>> guidance_;  ///< swarm -> (tick, guidance)
  /// swarm -> (learner, boot) of the guidance held: ticks order one learner boot's guidance only.
  std::map<int, std::pair<int, std::uint32_t>> guidance_source_;
  /// (boot, seq) -> unacknowledged sample; earlier boots' come back from the journal.
  std::map<std::pair<std::uint32_t, std::uint64_t>, Pending> outbox_;
  Journal* journal_ = nullptr;
  std::vector<Sample> zone_samples_;                   ///< everything sent to the zone learner
  long taken_ = 0;
  // lock-step
  std::optional<Command> cmd_;
  std::int64_t moved_ = -1, sampled_ = -1, switched_ = -1;
  std::int64_t answer_tick_ = 0;  ///< tick of the state this vehicle last answered with
  std::int64_t finish_tick_ = -1;
  bool finish_answered_ = false;
  std::optional<Sample> last_sample_;
  // real time
  double t0_ = 0.0;
  std::optional<double> clock_origin_;  ///< real time: an earlier boot's t0_ (its journal)
  GuidanceWatchdog watchdog_;
  double next_step_ = 0.0, last_sample_dist_ = -1e300, last_hold_sample_ = -1e300;
  double ls_;
  std::int64_t tick_ = 0;
  std::int64_t seen_tick_ = -1;
  std::uint64_t seen_version_ = 0;
  bool reported_done_ = false;
  double done_state_at_ = 0.0;  ///< real time: when the done state was last sent
  bool arriving_ = false;  ///< simulated motion: on the way to the step's end point
  double stall_from_ = 0.0;  ///< real time: the distance when the current stall window began
  int stall_steps_ = 0;      ///< real time: swarm steps in that window
  std::set<std::pair<int, int>> held_cells_;  ///< cells sampled while holding (one sample per cell)
  bool waiting_fix_ = false;
};

}  // namespace aquafel
