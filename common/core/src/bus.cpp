#include "aquafel/core/bus.hpp"

#include <algorithm>
#include <cstring>

namespace aquafel {

InMemoryBus::InMemoryBus(std::uint64_t seed, FaultPlan faults)
    : rng_(seed ^ 0x5bd1e9955bd1e995ULL), faults_(std::move(faults)), crash_done_(faults_.crashes.size(), false),
      busy_done_(faults_.busy.size(), false) {}

void InMemoryBus::add(const Address& a, Factory factory) { slots_[a].factory = std::move(factory); }

Role* InMemoryBus::role(const Address& a) {
  auto it = slots_.find(a);
  return it == slots_.end() ? nullptr : it->second.role.get();
}

void InMemoryBus::push(Event e) {
  e.seq = seq_++;
  queue_.push(std::move(e));
}

bool InMemoryBus::partitioned(const Address& a, double t) const {
  for (const auto& p : faults_.partitions)
    if (p.who == a && t >= p.from_s && t < p.to_s) return true;
  return false;
}

bool InMemoryBus::withheld(const Address& from, const Message& m, double t) const {
  for (const auto& w : faults_.withheld)
    if (w.who == from && t >= w.from_s && t < w.to_s && std::strcmp(message_name(m), w.message) == 0) return true;
  return false;
}

void InMemoryBus::publish(const Address& from, Outbox& out, double now) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const MessagePtr& m : out.messages()) {
    ++stats_.published;
    if (on_publish) on_publish(from, *m, now);
    for (auto& [to, slot] : slots_) {
      if (to == from || slot.gone) continue;
      if (partitioned(from, now) || partitioned(to, now) || withheld(from, *m, now)) {
        ++stats_.dropped;
        continue;
      }
      if (faults_.drop > 0.0 && u(rng_) < faults_.drop) {
        ++stats_.dropped;
        continue;
      }
      double t = now + faults_.delay_s;
      if (faults_.jitter_s > 0.0) t += faults_.jitter_s * u(rng_);
      push({t, 0, 0, to, from, m, -1});
    }
  }
  out.clear();
}

void InMemoryBus::reschedule(const Address& a, double now) {
  Slot& s = slots_.at(a);
  if (!s.role || s.role->finished()) return;
  const double w = std::max(s.role->wake_at(), now);
  if (w == kNever || w == s.scheduled_wake) return;
  s.scheduled_wake = w;
  push({w, 0, 1, a, a, nullptr, -1});
}

void InMemoryBus::boot(const Address& a, double now) {
  Slot& s = slots_.at(a);
  s.role = s.factory(++s.boot, s.journal);
  s.crashed = false;
  s.scheduled_wake = kNever;
  Outbox out;
  s.role->start(now, out);
  publish(a, out, now);
  reschedule(a, now);
}

InMemoryBus::Stats InMemoryBus::run(double until_s) {
  for (auto& [a, s] : slots_) boot(a, 0.0);
  for (std::size_t i = 0; i < faults_.crashes.size(); ++i)
    if (!faults_.crashes[i].when) push({faults_.crashes[i].at_s, 0, 2, faults_.crashes[i].who, {}, nullptr, int(i)});
  double now = 0.0;
  auto all_finished = [&]() {
    for (auto& [a, s] : slots_)
      if (!s.gone && (s.crashed || (s.role && !s.role->finished()))) return false;
    return true;
  };
  while (!queue_.empty() && !all_finished()) {
    Event e = queue_.top();
    queue_.pop();
    if (e.t > until_s) {
      stats_.timed_out = true;
      now = until_s;
      break;
    }
    now = e.t;
    Slot& s = slots_.at(e.to);
    if ((e.kind == 0 || e.kind == 1) && now < s.busy_until) {
      // Computing: a message waits until the role is done; its wake comes from reschedule then.
      if (e.kind == 0) push({s.busy_until, 0, 0, e.to, e.from, e.msg, -1});
      continue;
    }
    // This call of the role takes for_s (FaultPlan::Busy): its output leaves at the end.
    double took = 0.0;
    for (std::size_t i = 0; i < faults_.busy.size(); ++i)
      if ((e.kind == 0 || e.kind == 1) && !busy_done_[i] && faults_.busy[i].who == e.to && now >= faults_.busy[i].at_s &&
          s.role && !s.role->finished()) {
        busy_done_[i] = true;
        took += faults_.busy[i].for_s;
      }
    Outbox out;
    switch (e.kind) {
      case 0:
        if (!s.role || s.role->finished()) break;
        ++stats_.delivered;
        s.role->on_message(*e.msg, now, out);
        break;
      case 1:
        if (!s.role || s.role->finished() || e.t != s.scheduled_wake) break;
        s.scheduled_wake = kNever;
        if (now >= s.role->wake_at()) s.role->on_time(now, out);
        break;
      case 2: {
        if (!s.role) break;
        s.role.reset();
        s.crashed = true;
        ++stats_.crashes;
        const double after = faults_.crashes[e.index].restart_after_s;
        if (after >= 0.0) push({now + after, 0, 3, e.to, {}, nullptr, e.index});
        else s.gone = true;
        break;
      }
      case 3:
        ++stats_.restarts;
        boot(e.to, now);
        break;
    }
    if (s.role && took > 0.0) {
      s.busy_until = now + took;
      s.role->on_busy(took);
      s.scheduled_wake = kNever;  // its wake waits too
      publish(e.to, out, s.busy_until);
      reschedule(e.to, s.busy_until);
    } else if (s.role) {
      publish(e.to, out, now);
      reschedule(e.to, now);
    }
    for (std::size_t i = 0; i < faults_.crashes.size(); ++i) {
      const auto& c = faults_.crashes[i];
      if (c.when && !crash_done_[i] && c.when()) {
        crash_done_[i] = true;
        push({now, 0, 2, c.who, {}, nullptr, int(i)});
      }
    }
    if (after_event) after_event(now);
  }
  stats_.end_s = now;
  return stats_;
}

namespace {
constexpr double kDrainS = 0.05;  ///< run_role: at most this long on queued messages before the timers
/// run_role: a call of the role that took longer than this is reported to it (Role::on_busy).
constexpr double kBusyS = 0.05;
}  // namespace

std::string run_role(Role& role, Port& port, const std::function<bool()>& stop_requested,
                     const std::function<void()>& idle) {
  Outbox out;
  auto flush = [&]() {
    for (const MessagePtr& m : out.messages()) port.publish(*m);
    out.clear();
  };
  // Times one call of the role; a long one is the role's own computing (Role::on_busy).
  auto timed = [&](auto&& call) {
    const double t0 = port.now();
    call(t0);
    const double took = port.now() - t0;
    if (took > kBusyS) role.on_busy(took);
  };
  timed([&](double now) { role.start(now, out); });
  flush();
  Message m;
  Origin origin;
  while (!role.finished()) {
    if (idle) idle();
    if (stop_requested && stop_requested()) {
      role.stop(port.now(), out);
      flush();
      break;
    }
    // Wake at the role's time, and at least every 100 ms to see a stop request.
    const double deadline = std::min(role.wake_at(), port.now() + 0.1);
    auto handle = [&]() {
      const std::string refused = check_origin(m, origin);
      if (refused.empty()) {
        timed([&](double now) { role.on_message(m, now, out); });
        flush();
      } else {
        role.refuse(refused);
      }
    };
    if (port.receive(deadline, m, origin)) {
      handle();
      // What is already queued goes in before the timers (for up to kDrainS): after a long step
      // (a zone take-over's fit took 2.6 s) every peer's heartbeat is waiting, and leases
      // checked first found the whole fleet silent and declared it lost.
      const double until = port.now() + kDrainS;
      while (port.now() < until && port.receive(port.now(), m, origin)) handle();
    }
    const double now = port.now();
    if (now >= role.wake_at()) {
      timed([&](double) { role.on_time(now, out); });
      flush();
    }
  }
  return role.failure();
}

}  // namespace aquafel
