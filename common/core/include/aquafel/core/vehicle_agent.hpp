#pragma once
/// The vehicle role: the swarm step of Eq. egpsovel/egpsopo (or a lawnmower lane), projection
/// into the water, odometry, the personal best, and sampling. Time is the iteration count.
#include <cstdint>

#include "aquafel/core/messages.hpp"
#include "aquafel/core/parameters.hpp"
#include "aquafel/core/random.hpp"
#include "aquafel/core/water_keeper.hpp"

namespace aquafel {

/// Water-quality sensor at a position (simulated from a ground truth, replayed, or real).
class Sensor {
 public:
  virtual ~Sensor() = default;
  virtual double read(Vec2 position) = 0;
  /// The reading at mission clock `clock` (GroundTruth: the cells a boat at the mission's speed
  /// travels by then); a real probe reads now whatever the clock.
  virtual double read_at(Vec2 position, double clock) {
    (void)clock;
    return read(position);
  }
  /// Several water parameters (GpConfig::parameters): every parameter's reading at once (one
  /// probe frame), parameter 0 first. One parameter by default: read_at's.
  virtual std::vector<double> read_all(Vec2 position, double clock) { return {read_at(position, clock)}; }
};

enum class Motion { kSwarm, kLawnmower };

struct VehicleConfig {
  Motion motion = Motion::kSwarm;
  double vmax = 3.0;              ///< cells per iteration per axis
  double budget = 200.0;          ///< cells
  bool clip_to_budget = false;
  /// Every step's straight segment stays on water (WaterKeeper::around_land).
  bool keep_off_land = true;
  /// A swarm pull across an island is followed round it (WaterKeeper::toward).
  bool route_round_islands = false;
  double lawnmower_step = 2.0;    ///< cells
  /// Lawnmower sweep axis: 0 = along x (even vehicles in the authors' code), 1 = along y.
  int lawnmower_axis = 0;
  /// Authors' lawnmower (REFERENCE §9, reference profile): the first sample's value is recorded
  /// at the coordinates of the first lane step instead of the start cell.
  bool lawnmower_first_sample_shifted = false;
  StreamConfig stream;
  /// The water parameters: the PSO fitness (VehicleState::reading) is their contamination index.
  std::vector<WaterParameter> parameters;
  IndexRule index_rule = IndexRule::kWorst;
};

class VehicleAgent {
 public:
  /// `start` is projected into the safe area. `seed` drives the vehicle's draws (its own stream,
  /// or the fleet stream it replays, per `config.stream`).
  VehicleAgent(int id, Vec2 start, const WaterKeeper& keeper, VehicleConfig config,
               std::uint64_t seed, Sensor& sensor);

  int id() const { return id_; }
  const WaterKeeper& keeper() const { return *keeper_; }
  const VehicleState& state() const { return state_; }
  const std::vector<Vec2>& track() const { return track_; }

  /// One swarm iteration with the guidance of the vehicle's swarm.
  const VehicleState& step(const Guidance& g, std::int64_t tick);
  /// Ends the vehicle's mission where it is (real time: its swarm holds it still; VehicleRole).
  void stop() { state_.done = true; }
  /// The swarm update without moving (a real vehicle): updates the velocity and returns the next
  /// waypoint (in the safe area); the position then comes from observe_position().
  Vec2 plan_step(const Guidance& g);
  /// An observed position (e.g. GPS): the vehicle is where its position source says, odometry
  /// counts the move. Used by real vehicles instead of the simulated kinematics.
  /// `count` = false for the first fix (the vehicle was never where the simulation started it).
  void observe_position(Vec2 p, bool count = true);
  /// Takes a sample at the current (re-projected) position.
  Sample take_sample(std::int64_t tick);
  /// The mission clock of readings and samples (GroundTruth): lock-step, the vehicle's own
  /// distance; real time sets it from the elapsed mission time.
  double clock() const { return clock_ >= 0 ? clock_ : state_.distance; }
  void set_clock(double clock) { clock_ = clock; }
  /// Joins the sub-swarm of its action zone. With `zone_memory`, the personal best becomes
  /// zone-restricted: it restarts at the current position if that lies in the zone (else at the
  /// zone centre, with no value) and only readings inside the zone can replace it.
  void on_zone_plan(const ZonePlan& plan, bool zone_memory);
  int zone() const { return zone_; }
  /// A restarted vehicle continues from the state the server last had of it (odometry,
  /// position, velocity, personal best).
  void resume(const VehicleState& s);

 private:
  double clock_ = -1.0;  ///< < 0: the distance travelled
  void move_swarm(const Guidance& g);
  Vec2 swarm_target(const Guidance& g);
  void move_lawnmower();
  void advance_to(Vec2 target);
  /// `to`, or where the vehicle gets without crossing land (config_.keep_off_land).
  Vec2 off_land(Vec2 from, Vec2 to) const;
  double uniform(double hi) { return rng_.uniform(hi); }
  /// The PSO fitness at p: the reading (one parameter) or the readings' contamination index.
  double fitness_at(Vec2 p);

  int id_;
  const WaterKeeper* keeper_;
  VehicleConfig config_;
  VehicleRandom rng_;
  Sensor* sensor_;
  VehicleState state_;
  std::vector<Vec2> track_;
  std::uint64_t seq_ = 0;
  Vec2 lane_dir_, turn_dir_;
  int zone_ = -1;
  std::vector<int> zone_of_;  ///< per water index: zone (a copy of the plan's)
  bool zone_memory_ = false;
  int stalled_ = 0;  ///< consecutive iterations without progress (kNearestSafe only)
  bool in_own_zone(Vec2 p) const;
};

}  // namespace aquafel
