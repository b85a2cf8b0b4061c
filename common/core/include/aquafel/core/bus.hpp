#pragma once
/// Buses and drivers: what carries the roles' messages and sequences their time.
///
/// - InMemoryBus runs every role of a mission in one process on virtual time (a discrete-event
///   driver): deterministic for a seed, with injected faults (drop with probability p, delay and
///   jitter, partition of an endpoint for a window, crash and restart of a role with its journal
///   kept). The in-process run (simulate) and the fault tests use it.
/// - Port + run_role() run one role against any transport on the caller's clock (the DDS bus of
///   common/dds, in the executables).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <queue>
#include <random>
#include <vector>

#include "aquafel/core/role.hpp"

namespace aquafel {

struct FaultPlan {
  double drop = 0.0;      ///< probability that one delivery (one link, one message) is lost
  double delay_s = 0.0;   ///< latency of every delivery
  double jitter_s = 0.0;  ///< extra uniform latency in [0, jitter_s) (reorders messages)
  struct Partition {
    Address who;
    double from_s = 0.0, to_s = 0.0;  ///< nothing reaches or leaves `who` in [from, to)
  };
  struct Crash {
    Address who;
    double at_s = 0.0;
    double restart_after_s = -1.0;  ///< < 0: never restarts
    /// Alternatively: crash when `when` first holds (checked after every event), e.g. at a
    /// fraction of the mission. Then at_s is ignored.
    std::function<bool()> when;
  };
  std::vector<Partition> partitions;
  std::vector<Crash> crashes;
  /// One message kind from one role lost in [from_s, to_s) (e.g. a vehicle heard by its
  /// heartbeats while the topic of its answers is still being matched).
  struct Withheld {
    Address who;
    const char* message = "";  ///< message_name() of the alternative, e.g. "vehicle_state"
    double from_s = 0.0, to_s = 0.0;
  };
  std::vector<Withheld> withheld;
  /// A role computing: its first call at or after at_s takes for_s seconds (a GP fit on a large
  /// lake). What it sends then leaves at the end, what reaches it meanwhile waits, and the bus
  /// reports the time to it (Role::on_busy) as run_role does over DDS.
  struct Busy {
    Address who;
    double at_s = 0.0, for_s = 0.0;
  };
  std::vector<Busy> busy;
};

class InMemoryBus {
 public:
  /// Builds a role instance; `boot` grows with every restart; `journal` survives restarts.
  using Factory = std::function<std::unique_ptr<Role>(std::uint32_t boot, Journal& journal)>;
  struct Stats {
    long published = 0, delivered = 0, dropped = 0, crashes = 0, restarts = 0;
    double end_s = 0.0;
    bool timed_out = false;
  };

  explicit InMemoryBus(std::uint64_t seed, FaultPlan faults = {});
  void add(const Address& a, Factory factory);
  /// Runs until every role finished (crashed roles that never restart count as finished) or
  /// `until_s` virtual seconds passed.
  Stats run(double until_s);
  /// The live instance of a role (nullptr while crashed).
  Role* role(const Address& a);
  const Stats& stats() const { return stats_; }
  /// Called after every event (fault conditions, observers).
  std::function<void(double now)> after_event;
  /// Called for every message a role publishes, before the faults decide who gets it (observers).
  std::function<void(const Address& from, const Message& m, double now)> on_publish;

 private:
  struct Slot {
    Factory factory;
    std::unique_ptr<Role> role;
    MemoryJournal journal;
    std::uint32_t boot = 0;
    double scheduled_wake = kNever;
    bool crashed = false;
    bool gone = false;  ///< crashed for good
    double busy_until = -1.0;  ///< computing until then (FaultPlan::Busy): its events wait
  };
  struct Event {
    double t;
    std::uint64_t seq;
    int kind;  ///< 0 deliver, 1 wake, 2 crash, 3 restart
    Address to;
    Address from;
    MessagePtr msg;
    int index;  ///< crash index
    bool operator>(const Event& o) const { return t != o.t ? t > o.t : seq > o.seq; }
  };
  void push(Event e);
  void publish(const Address& from, Outbox& out, double now);
  void reschedule(const Address& a, double now);
  bool partitioned(const Address& a, double t) const;
  bool withheld(const Address& from, const Message& m, double t) const;
  void boot(const Address& a, double now);

  std::mt19937_64 rng_;
  FaultPlan faults_;
  std::map<Address, Slot> slots_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> queue_;
  std::uint64_t seq_ = 0;
  std::vector<bool> crash_done_;
  std::vector<bool> busy_done_;
  Stats stats_;
};

/// One role's connection to a bus on the caller's clock (seconds).
class Port {
 public:
  virtual ~Port() = default;
  virtual double now() = 0;
  virtual void publish(const Message& m) = 0;
  /// The next message, waiting at most until `deadline`; false if none came.
  virtual bool receive(double deadline, Message& out) = 0;
  /// The same, with who wrote it as far as the transport can vouch (default: unchecked).
  virtual bool receive(double deadline, Message& out, Origin& origin) {
    origin = Origin{};
    return receive(deadline, out);
  }
};

/// Runs one role over a port until it finishes or `stop_requested()` (then the role stops
/// cleanly). A message whose origin may not speak for it (check_origin) never reaches the role:
/// it is counted in the role's rejections. `idle` (optional) runs at least every 100 ms. Returns the role's failure ("" = none).
std::string run_role(Role& role, Port& port, const std::function<bool()>& stop_requested,
                     const std::function<void()>& idle = {});

}  // namespace aquafel
