#pragma once
/// A zone node's or a vehicle's link to the server, the part of the protocol both share: say
/// Hello until welcomed (backing off), heartbeat every period, join again when the server comes
/// back with a new boot, and give up when it has been silent for server_gone_s.
#include <algorithm>
#include <string>

#include "aquafel/core/role.hpp"

namespace aquafel {

class ServerLink {
 public:
  ServerLink(Address self, std::uint32_t boot, const ProtocolConfig& protocol)
      : self_(self), boot_(boot), pc_(protocol) {}

  void start(double now, Outbox& out) {
    heard_ = now;
    last_sent_ = now;
    hello(now, out);
  }
  /// Anything the server said.
  void heard(double now) { heard_ = now; }
  /// The role was busy computing (Role::on_busy): the server's silence is counted without it.
  void on_busy(double seconds) { heard_ += seconds; }
  /// The server's heartbeat; true when it restarted (new boot) and this role joins again.
  bool on_heartbeat(const Heartbeat& hb, double now, Outbox& out) {
    heard_ = now;
    if (!welcomed_ || hb.boot == server_boot_) return false;
    welcomed_ = false;
    hello(now, out);
    return true;
  }
  /// A Welcome; true when it answers this role's Hello (the first one of this server boot).
  bool on_welcome(const Welcome& w, double now) {
    heard_ = now;
    if (w.to != self_ || w.boot != boot_) return false;
    welcomed_ = true;
    server_boot_ = w.server_boot;
    return true;
  }
  /// Hellos and heartbeats due by now; false (with `why`) once the server is gone.
  bool tick(double now, Outbox& out, std::string* why) {
    if (!welcomed_ && now >= next_hello_) {
      out.send(Hello{self_, boot_});
      period_ = std::min(period_ * 2.0, pc_.retry_max_s);
      next_hello_ = now + period_;
    }
    if (now - heard_ > pc_.server_gone_s) {
      *why = "the server has been silent for " + std::to_string(pc_.server_gone_s) + " s";
      return false;
    }
    // A heartbeat every period, whatever else was sent: the server may read none of the rest.
    if (now - last_sent_ >= pc_.heartbeat_s) {
      out.send(Heartbeat{self_, boot_});
      last_sent_ = now;
    }
    return true;
  }
  /// How long the server has been silent.
  double silent_for(double now) const { return now - heard_; }
  /// After this role's last answer of the mission (FINISH answered, nothing left to send): the
  /// server, silent for a lease since, has ended (its SHUTDOWN was lost on a slow link) or is
  /// down with everything from this role journaled. True when the role should end, not fail.
  bool over_after_finish(double now) const { return now - heard_ > pc_.lease_s; }
  double next_wake() const { return std::min(last_sent_ + pc_.heartbeat_s, welcomed_ ? kNever : next_hello_); }
  bool welcomed() const { return welcomed_; }
  /// 0 until the first Welcome.
  std::uint32_t server_boot() const { return server_boot_; }

 private:
  void hello(double now, Outbox& out) {
    out.send(Hello{self_, boot_});
    period_ = pc_.retry_s;
    next_hello_ = now + period_;
  }
  Address self_;
  std::uint32_t boot_;
  ProtocolConfig pc_;
  bool welcomed_ = false;
  std::uint32_t server_boot_ = 0;
  double heard_ = 0.0, last_sent_ = 0.0, next_hello_ = 0.0, period_ = 0.0;
};

}  // namespace aquafel
