#include "run/wire_rates.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace aquafel::tools {

WireRates::WireRates(const IsolatedNetwork& net, std::string progress_path, double period_s)
    : net_(net), progress_path_(std::move(progress_path)), period_s_(period_s) {}

void WireRates::tick(double elapsed_s) {
  if (!samples_.empty() && elapsed_s - samples_.back().t < period_s_) return;
  if (steady_from_ < 0) {
    std::ifstream in(progress_path_);
    if (in) {
      std::stringstream ss;
      ss << in.rdbuf();
      try {
        if (nlohmann::json::parse(ss.str()).at("fraction").get<double>() > 0) steady_from_ = elapsed_s;
      } catch (const std::exception&) {
        // being written: next time
      }
    }
  }
  try {
    samples_.push_back({elapsed_s, net_.all_counters()});
  } catch (const std::exception&) {
    // a namespace being torn down at the end: the last sample stands
  }
}

void WireRates::mark_first_exit(double elapsed_s) {
  if (first_exit_ < 0) first_exit_ = elapsed_s;
}

nlohmann::json WireRates::report() const {
  nlohmann::json j = nlohmann::json::object();
  if (samples_.size() < 2) return j;
  const Snapshot& first = samples_.front();
  const Snapshot& last = samples_.back();
  // Steady window: the last sample at or before the first exit, from the first after the start.
  const Snapshot* s0 = nullptr;
  const Snapshot* s1 = nullptr;
  for (const auto& s : samples_) {
    if (steady_from_ >= 0 && s.t >= steady_from_ && !s0) s0 = &s;
    if (first_exit_ < 0 || s.t <= first_exit_) s1 = &s;
  }
  const bool steady = s0 && s1 && s1->t > s0->t;
  if (steady) j["steady_window_s"] = {s0->t, s1->t};
  auto kbps = [](unsigned long long a, unsigned long long b, double dt) {
    return dt > 0 ? 8.0 * double(b - std::min(a, b)) / dt / 1000.0 : 0.0;
  };
  nlohmann::json hosts = nlohmann::json::object();
  for (std::size_t i = 0; i < last.hosts.size() && i < first.hosts.size(); ++i) {
    const double dt = last.t - first.t;
    nlohmann::json h = {{"tx_kbps", kbps(first.hosts[i].first, last.hosts[i].first, dt)},
                        {"rx_kbps", kbps(first.hosts[i].second, last.hosts[i].second, dt)}};
    if (steady && i < s0->hosts.size() && i < s1->hosts.size()) {
      const double sd = s1->t - s0->t;
      h["steady_tx_kbps"] = kbps(s0->hosts[i].first, s1->hosts[i].first, sd);
      h["steady_rx_kbps"] = kbps(s0->hosts[i].second, s1->hosts[i].second, sd);
    }
    hosts[net_.host(int(i)).name] = h;
  }
  j["hosts"] = hosts;
  j["sampled_s"] = {first.t, last.t};
  return j;
}

}  // namespace aquafel::tools
