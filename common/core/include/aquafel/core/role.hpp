#pragma once
/// A role of the service (server, zone node, vehicle) as a message-driven state machine: it
/// consumes messages and the time, and returns the messages to publish and when to wake it. It
/// performs no I/O and never blocks; a driver (drivers.hpp) runs it over a bus.
#include <limits>
#include <string>
#include <vector>

#include "aquafel/core/admission.hpp"
#include "aquafel/core/protocol.hpp"

namespace aquafel {

inline constexpr double kNever = std::numeric_limits<double>::infinity();

class Role {
 public:
  virtual ~Role() = default;
  virtual Address address() const = 0;
  /// First call, at the driver's start time.
  virtual void start(double now, Outbox& out) = 0;
  /// A message published by another role.
  virtual void on_message(const Message& m, double now, Outbox& out) = 0;
  /// Called once `now >= wake_at()`.
  virtual void on_time(double now, Outbox& out) = 0;
  /// When the role next wants on_time() (kNever = only on messages).
  virtual double wake_at() const = 0;
  /// The role has ended (mission over, given up, or stopped).
  virtual bool finished() const = 0;
  /// Stop now (SIGTERM): say Bye and finish.
  virtual void stop(double now, Outbox& out) = 0;
  /// The role computed for `seconds` in one call (its driver measured it: a GP fit on a large
  /// lake, a zone take-over). Its peers' messages of that time are still queued, so that time
  /// does not count as their silence: a role moves its waits for peers (leases, answer
  /// deadlines, join windows) on by it. Default: nothing to move.
  virtual void on_busy(double seconds) { (void)seconds; }
  /// Why the role ended in failure ("" = it did not).
  virtual std::string failure() const { return {}; }
  /// What this role refused, by reason key: messages whose writer may not speak for them
  /// (counted by the driver, see run_role) and samples its learners refused.
  virtual Rejections rejections() const { return refused_; }
  /// The driver refused a message before the role saw it.
  void refuse(const std::string& reason_key) { ++refused_[reason_key]; }

 protected:
  Rejections refused_;
};

/// Durable state behind a small interface: an append-only log of records that survives a crash
/// of the role (a file with fsync at the edge, memory in tests). The core stays pure.
class Journal {
 public:
  virtual ~Journal() = default;
  /// Appends one record durably (returns when it would survive a crash).
  virtual void append(const std::string& record) = 0;
  /// Appends one record that must survive a crash of the process but not of the machine (the
  /// kernel holds it; no sync): acknowledgements, which at worst are redone after a power cut.
  virtual void append_unsynced(const std::string& record) { append(record); }
  /// Every record appended so far, in order (a torn last record is not returned).
  virtual std::vector<std::string> records() const = 0;
};

class MemoryJournal : public Journal {
 public:
  void append(const std::string& record) override { records_.push_back(record); }
  std::vector<std::string> records() const override { return records_; }

 private:
  std::vector<std::string> records_;
};

/// One detected fault, as a role saw it (the report's "faults" and "lost" lists).
struct PeerEvent {
  Address peer;
  std::string what;          ///< "lost", "back", "restarted", "zone taken over by the server", ...
  double last_heard = 0.0;   ///< when the peer was last heard (s, the role's clock)
  double detected = 0.0;     ///< when the role decided (s)
};

}  // namespace aquafel
