#include "aquafel/core/admission.hpp"

#include <algorithm>
#include <cmath>

namespace aquafel {

void merge_into(Rejections& into, const Rejections& from) {
  for (const auto& [k, n] : from) into[k] += n;
}

namespace {
bool is(const Origin& o, RoleKind role, int id) { return o.who.role == role && (role == RoleKind::kServer || o.who.id == id); }
bool server(const Origin& o) { return o.who.role == RoleKind::kServer; }
// A learner's message: -1 = the server; k = zone node k, or the server hosting zone k.
bool learner(const Origin& o, int k) { return server(o) || (k >= 0 && is(o, RoleKind::kNode, k)); }
}  // namespace

std::string check_origin(const Message& m, const Origin& o) {
  if (o.kind == Origin::Kind::kUnchecked) return "";
  if (o.kind == Origin::Kind::kUnknown) return reason::kUnknownWriter;
  const bool ok = std::visit(
      [&o](const auto& x) -> bool {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Command> || std::is_same_v<T, Welcome> || std::is_same_v<T, PlanMsg> ||
                      std::is_same_v<T, ExplorationData>)
          return server(o);
        else if constexpr (std::is_same_v<T, Hello> || std::is_same_v<T, Heartbeat> || std::is_same_v<T, Bye>)
          return x.from == o.who;
        else if constexpr (std::is_same_v<T, VehicleState>)
          return is(o, RoleKind::kVehicle, x.vehicle);
        else if constexpr (std::is_same_v<T, SampleMsg>)
          return is(o, RoleKind::kVehicle, x.sample.vehicle);
        else if constexpr (std::is_same_v<T, SampleAck>)
          return learner(o, x.learner);
        else if constexpr (std::is_same_v<T, GuidanceMsg>)
          return learner(o, x.guidance.swarm);
        else if constexpr (std::is_same_v<T, FitReportMsg>)
          return learner(o, x.report.learner);
        else if constexpr (std::is_same_v<T, ZoneModelMsg>)
          return learner(o, x.model.zone);
        else
          return false;
      },
      m);
  return ok ? "" : reason::kIdentityMismatch;
}

PlausibilityConfig plausibility_of(const MissionConfig& m) {
  PlausibilityConfig c;
  c.has_range = m.sensor_range_set;
  c.range_lo = m.sensor_range_lo;
  c.range_hi = m.sensor_range_hi;
  c.max_step_cells = std::max(m.vmax * std::sqrt(2.0), m.lawnmower_step);
  return c;
}

std::pair<std::string, std::string> SampleScreen::check(const Sample& s) const {
  const std::string who = " from vehicle " + std::to_string(s.vehicle);
  if (c_.has_range && !(s.value >= c_.range_lo && s.value <= c_.range_hi))
    return {reason::kOutOfRange, "sample value " + std::to_string(s.value) + " outside the sensor range [" +
                                     std::to_string(c_.range_lo) + ", " + std::to_string(c_.range_hi) + "]" + who};
  if (c_.max_step_cells > 0) {
    auto it = last_.find({s.vehicle, s.boot});
    if (it != last_.end()) {
      const Sample& p = it->second;
      const double ticks = std::fabs(double(s.tick - p.tick));
      // Or the cells a boat travels between the two samples' mission clocks: in real time a
      // vehicle starved of CPU moves several steps' worth between two ticks (a restarted boat's
      // sample was refused so, and counted as lost).
      const double travelled = std::fabs(s.clock - p.clock);
      const double allowed = std::max(c_.max_step_cells * ticks, travelled) + c_.slack_cells;
      const double moved = distance(s.position, p.position);
      if (moved > allowed)
        return {reason::kTooFast, "position jump of " + std::to_string(moved) + " cells in " +
                                      std::to_string(static_cast<long long>(ticks)) + " ticks (at most " +
                                      std::to_string(allowed) + ")" + who};
    }
  }
  return {"", ""};
}

void SampleScreen::accept(const Sample& s) {
  auto& last = last_[{s.vehicle, s.boot}];
  if (last.vehicle < 0 || s.tick >= last.tick) last = s;  // keep the latest (samples may arrive out of order)
}

}  // namespace aquafel
