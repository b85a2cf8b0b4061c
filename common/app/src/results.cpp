#include "aquafel/app/results.hpp"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "aquafel/io/formats.hpp"

namespace aquafel::app {
namespace {
void write_json(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write");
  f << std::setprecision(17) << j.dump(1) << "\n";
}
}  // namespace

void write_run_result(const std::string& path, const RunResult& r) {
  nlohmann::json j;
  j["mean"] = r.mean;
  j["stddev"] = r.stddev;
  if (!r.extra_mean.empty()) {  // several water parameters: parameters 1..K-1
    j["extra_mean"] = r.extra_mean;
    j["extra_stddev"] = r.extra_stddev;
  }
  j["distances"] = r.distances;
  nlohmann::json tracks = nlohmann::json::array();
  for (const auto& t : r.tracks) {
    nlohmann::json tj = nlohmann::json::array();
    for (const auto& p : t) tj.push_back({p.x, p.y});
    tracks.push_back(tj);
  }
  j["tracks"] = tracks;
  j["samples"] = r.samples;
  j["fits"] = r.fits;
  j["iterations"] = r.iterations;
  j["switch_samples"] = r.switch_samples;
  j["rejected_samples"] = r.rejected_samples;
  j["delivery"] = {{"accepted", r.delivery.accepted}, {"rejected", r.delivery.rejected},
                   {"duplicates", r.delivery.duplicates}};
  j["model"] = {{"backend", r.model.backend},
                {"cells", r.model.cells},
                {"nodes", r.model.nodes},
                {"samples", r.model.samples},
                {"refreshes", r.model.refreshes},
                {"refresh_s_median", r.model.refresh_s_median},
                {"refresh_s_max", r.model.refresh_s_max}};
  if (!r.zone_drifts.empty() || !(r.drift == Vec2{})) {
    nlohmann::json zones = nlohmann::json::array();
    for (const Vec2& v : r.zone_drifts) zones.push_back({v.x, v.y});
    nlohmann::json evidence = nlohmann::json::array();
    for (const CurrentEvidence& e : r.current_evidence)
      evidence.push_back({{"zone", e.zone}, {"current", {e.current.x, e.current.y}}, {"gain", e.gain}, {"profile", e.profile}});
    j["drift"] = {{"lake", {r.drift.x, r.drift.y}}, {"gain", r.drift_gain},          {"zones", zones},
                  {"evidence", evidence},           {"map_clock", r.map_clock}};
  }
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : r.events)
    events.push_back({{"peer", to_string(e.peer)}, {"what", e.what}, {"last_heard_s", e.last_heard},
                      {"detected_s", e.detected}});
  j["events"] = events;
  j["plan"] = {{"radius", r.plan.zones.radius},      {"centre", r.plan.zones.centre},
               {"peak", r.plan.zones.peak},          {"cells", r.plan.zones.cells},
               {"priority", r.plan.zones.priority},  {"assignment", r.plan.assignment}};
  write_json(path, j);
}

RunResult read_run_result(const std::string& path) {
  RunResult r;
  try {
    const auto j = nlohmann::json::parse(io::read_file(path));
    r.mean = j.at("mean").get<std::vector<double>>();
    r.stddev = j.at("stddev").get<std::vector<double>>();
    if (j.contains("extra_mean")) {
      r.extra_mean = j.at("extra_mean").get<std::vector<std::vector<double>>>();
      r.extra_stddev = j.at("extra_stddev").get<std::vector<std::vector<double>>>();
      if (r.extra_stddev.size() != r.extra_mean.size()) throw std::runtime_error("extra_mean and extra_stddev differ in count");
      for (std::size_t k = 0; k < r.extra_mean.size(); ++k)
        if (r.extra_mean[k].size() != r.mean.size() || r.extra_stddev[k].size() != r.mean.size())
          throw std::runtime_error("parameter " + std::to_string(k + 1) + "'s map is not one value per water cell");
    }
    r.distances = j.at("distances").get<std::vector<double>>();
    for (const auto& t : j.at("tracks")) {
      std::vector<Vec2> track;
      for (const auto& p : t) track.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
      r.tracks.push_back(std::move(track));
    }
    r.samples = j.at("samples").get<int>();
    r.fits = j.at("fits").get<int>();
    r.iterations = j.at("iterations").get<int>();
    r.switch_samples = j.at("switch_samples").get<int>();
    r.rejected_samples = j.at("rejected_samples").get<int>();
    if (j.contains("delivery")) {
      const auto& d = j.at("delivery");
      r.delivery.accepted = d.at("accepted").get<long>();
      r.delivery.rejected = d.at("rejected").get<long>();
      r.delivery.duplicates = d.at("duplicates").get<long>();
    }
    if (j.contains("model")) {
      const auto& m = j.at("model");
      r.model.backend = m.at("backend").get<std::string>();
      r.model.cells = m.at("cells").get<int>();
      r.model.nodes = m.at("nodes").get<int>();
      r.model.samples = m.at("samples").get<int>();
      r.model.refreshes = m.at("refreshes").get<int>();
      r.model.refresh_s_median = m.at("refresh_s_median").get<double>();
      r.model.refresh_s_max = m.at("refresh_s_max").get<double>();
    }
    if (j.contains("drift")) {
      const auto& d = j.at("drift");
      r.drift = {d.at("lake").at(0).get<double>(), d.at("lake").at(1).get<double>()};
      for (const auto& v : d.at("zones")) r.zone_drifts.push_back({v.at(0).get<double>(), v.at(1).get<double>()});
      r.drift_gain = d.value("gain", 0.0);
      if (d.contains("evidence"))
        for (const auto& e : d.at("evidence"))
          r.current_evidence.push_back({e.at("zone").get<int>(),
                                        {e.at("current").at(0).get<double>(), e.at("current").at(1).get<double>()},
                                        e.at("gain").get<double>(), e.value("profile", std::vector<float>{})});
      r.map_clock = d.at("map_clock").get<double>();
    }
    if (j.contains("events"))
      for (const auto& e : j.at("events")) {
        PeerEvent pe;
        if (!parse_address(e.at("peer").get<std::string>(), &pe.peer)) throw std::runtime_error("bad peer in events");
        pe.what = e.at("what").get<std::string>();
        pe.last_heard = e.at("last_heard_s").get<double>();
        pe.detected = e.at("detected_s").get<double>();
        r.events.push_back(pe);
      }
    const auto& p = j.at("plan");
    r.plan.zones.radius = p.at("radius").get<double>();
    r.plan.zones.centre = p.at("centre").get<std::vector<int>>();
    r.plan.zones.peak = p.at("peak").get<std::vector<double>>();
    r.plan.zones.cells = p.at("cells").get<std::vector<std::vector<int>>>();
    r.plan.zones.priority = p.at("priority").get<std::vector<double>>();
    r.plan.assignment = p.at("assignment").get<std::vector<int>>();
    r.plan.zones.zone_of.assign(r.mean.size(), -1);
    for (std::size_t k = 0; k < r.plan.zones.cells.size(); ++k)
      for (int i : r.plan.zones.cells[k]) r.plan.zones.zone_of.at(i) = int(k);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a run result: " + e.what());
  }
  return r;
}

void write_rejections(const std::string& path, const Rejections& r) {
  nlohmann::json j;
  j["rejections"] = nlohmann::json::object();
  for (const auto& [k, n] : r) j["rejections"][k] = n;
  std::ofstream f(path, std::ios::trunc);
  f << j.dump(2) << "\n";
}

Rejections read_rejections(const std::string& path) {
  Rejections r;
  std::ifstream f(path);
  if (!f) return r;
  const auto j = nlohmann::json::parse(f, nullptr, false);
  if (j.is_discarded() || !j.contains("rejections")) return r;
  for (const auto& [k, n] : j["rejections"].items()) r[k] = n.get<long>();
  return r;
}

void write_progress(const std::string& path, double fraction, std::int64_t tick, const std::vector<int>* assignment,
                    int zones) {
  const std::string tmp = path + ".tmp";
  nlohmann::json j = {{"fraction", fraction}, {"tick", tick}};
  if (assignment) j["plan"] = {{"zones", zones}, {"assignment", *assignment}};
  write_json(tmp, j);
  std::rename(tmp.c_str(), path.c_str());
}

void write_traffic(const std::string& path, const std::string& role, int id,
                   const dds::TrafficReport& report) {
  nlohmann::json j;
  j["role"] = role;
  j["id"] = id;
  j["topics"] = nlohmann::json::object();
  for (const auto& [name, c] : report.topics)
    j["topics"][name] = {{"sent_messages", c.sent_messages},
                         {"sent_bytes", c.sent_bytes},
                         {"received_messages", c.received_messages},
                         {"received_bytes", c.received_bytes}};
  if (report.radio.pace_kbps > 0)
    j["radio"] = {{"pace_kbps", report.radio.pace_kbps},
                  {"sent_bytes", report.radio.sent_bytes},
                  {"dropped_datagrams", report.radio.dropped_datagrams},
                  {"handshakes_kept_back", report.radio.handshakes_kept_back},
                  {"max_queued_bytes", report.radio.max_queued_bytes}};
  write_json(path, j);
}

}  // namespace aquafel::app
