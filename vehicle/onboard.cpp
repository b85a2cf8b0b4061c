#include "onboard.hpp"

#include <fcntl.h>
#include <gps.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "aquafel/app/unique_fd.hpp"
#include "aquafel/core/simulator.hpp"

namespace aquafel::vehicle {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

/// The last numeric field of a line ("0.42" or "2026-12-12T10:00:00,0.42"), or NaN.
double last_number(const std::string& line) {
  const auto f = split(line, ',');
  if (f.empty()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(f.back().c_str(), &end);
  return (end && end != f.back().c_str()) ? v : NAN;
}

}  // namespace

std::map<std::string, double> named_values(const std::string& line) {
  std::map<std::string, double> out;
  for (const std::string& field : split(line, ',')) {
    const auto sep = field.find_first_of("=:");
    if (sep == std::string::npos) continue;
    std::string name = field.substr(0, sep);
    name.erase(0, name.find_first_not_of(" \t$"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (name.empty()) continue;
    for (char& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    const std::string rest = field.substr(sep + 1);
    char* end = nullptr;
    const double v = std::strtod(rest.c_str(), &end);
    if (end != rest.c_str() && std::isfinite(v)) out[name] = v;  // units after the number are ignored
  }
  return out;
}

namespace {

/// The values of `fields` (lower case) in a line: from its named fields, or with a single field
/// and no names, the line's last number.
bool values_of(const std::string& line, const std::vector<std::string>& fields, std::vector<double>& out) {
  out.assign(fields.empty() ? 1 : fields.size(), NAN);
  if (fields.empty()) {
    out[0] = last_number(line);
    return std::isfinite(out[0]);
  }
  const auto named = named_values(line);
  bool any = false;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const auto it = named.find(fields[k]);
    if (it != named.end()) out[k] = it->second, any = true;
  }
  return any;
}

/// A sensor of K parameters: one frame's values (values()), the first one alone for read().
class MultiValueSensor : public Sensor {
 public:
  double read(Vec2) override { return values().at(0); }
  std::vector<double> read_all(Vec2, double) override { return values(); }

 protected:
  virtual const std::vector<double>& values() = 0;
};

class GpsdPosition : public PositionSource {
 public:
  GpsdPosition(const std::string& host, const std::string& port, const LakeMap& map)
      : map_(&map), where_(host + ":" + port) {
    if (!map.georeference())
      throw std::invalid_argument("--position gpsd needs a map with a georeference (a lon/lat GeoJSON outline)");
    if (gps_open(host.c_str(), port.c_str(), &data_) != 0)
      throw std::runtime_error("cannot connect to gpsd at " + where_ + ": " + gps_errstr(errno));
    gps_stream(&data_, WATCH_ENABLE | WATCH_JSON, nullptr);
    open_ = true;
  }
  ~GpsdPosition() override {
    if (open_) {
      gps_stream(&data_, WATCH_DISABLE, nullptr);
      gps_close(&data_);
    }
  }
  std::optional<Vec2> poll() override {
    std::optional<Vec2> out;
    while (gps_waiting(&data_, 0)) {
      if (gps_read(&data_, nullptr, 0) == -1) break;
      if (data_.fix.mode >= MODE_2D && std::isfinite(data_.fix.latitude) && std::isfinite(data_.fix.longitude)) {
        Vec2 c;
        map_->cells_from_lonlat(data_.fix.longitude, data_.fix.latitude, &c);
        out = c;
      }
    }
    return out;
  }
  std::string describe() const override { return "gpsd at " + where_; }

 private:
  const LakeMap* map_;
  std::string where_;
  gps_data_t data_{};
  bool open_ = false;
};

class ReplaySensor : public MultiValueSensor {
 public:
  ReplaySensor(const std::string& path, const MissionClock& clock, std::vector<std::string> fields)
      : clock_(&clock), fields_(std::move(fields)) {
    std::ifstream f(path);
    if (!f) throw std::runtime_error(path + ": cannot open the sensor log");
    std::string line;
    int n = 0;
    while (std::getline(f, line)) {
      ++n;
      if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) continue;
      const auto parts = split(line, ',');
      char* end = nullptr;
      const double t = parts.empty() ? NAN : std::strtod(parts[0].c_str(), &end);
      std::vector<double> v;
      values_of(line.substr(line.find(',') == std::string::npos ? line.size() : line.find(',') + 1), fields_, v);
      bool complete = parts.size() >= 2 && std::isfinite(t);
      for (double x : v) complete = complete && std::isfinite(x);
      if (!complete) {
        std::string want = "time_s,value";
        if (!fields_.empty()) {
          want = "time_s";
          for (const auto& name : fields_) want += "," + name + "=VALUE";
        }
        throw std::runtime_error(path + ":" + std::to_string(n) + ": expected '" + want + "'");
      }
      if (!log_.empty() && t < log_.back().first)
        throw std::runtime_error(path + ":" + std::to_string(n) + ": times must not decrease");
      log_.push_back({t, v});
    }
    if (log_.empty()) throw std::runtime_error(path + ": no record");
  }

 protected:
  const std::vector<double>& values() override {
    // The latest record at or before the mission time (the first before the log starts).
    std::size_t i = 0;
    while (i + 1 < log_.size() && log_[i + 1].first <= clock_->now) ++i;
    return log_[i].second;
  }

 private:
  const MissionClock* clock_;
  std::vector<std::string> fields_;
  std::vector<std::pair<double, std::vector<double>>> log_;
};

/// Latest values from lines arriving on a UDP port (127.0.0.1 by default) or a serial device:
/// one number per line ("0.42", "...,0.42"), or named fields ("pH=7.81,Turb=3.2 NTU").
class LineSensor : public MultiValueSensor {
 public:
  LineSensor(app::UniqueFd fd, std::vector<std::string> fields)
      : fd_(std::move(fd)), fields_(std::move(fields)), latest_(fields_.empty() ? 1 : fields_.size(), NAN) {}

 protected:
  const std::vector<double>& values() override {
    char buf[512];
    for (;;) {
      const ssize_t n = ::read(fd_.get(), buf, sizeof buf - 1);
      if (n <= 0) break;
      pending_.append(buf, static_cast<std::size_t>(n));
      std::size_t nl;
      std::vector<double> v;
      while ((nl = pending_.find('\n')) != std::string::npos) {
        if (values_of(pending_.substr(0, nl), fields_, v))
          for (std::size_t k = 0; k < v.size(); ++k)
            if (std::isfinite(v[k])) latest_[k] = v[k];  // a field a frame lacks keeps its last value
        pending_.erase(0, nl + 1);
      }
      if (pending_.size() > 4096) pending_.clear();
    }
    return latest_;  // NaN until the instrument spoke: the learners refuse NaN samples
  }

 private:
  app::UniqueFd fd_;
  std::vector<std::string> fields_;
  std::string pending_;
  std::vector<double> latest_;
};

class LineWaypoints : public WaypointOutput {
 public:
  LineWaypoints(app::UniqueFd fd, const LakeMap& map) : fd_(std::move(fd)), map_(&map) {}
  void send(Vec2 c, bool hold) override {
    double lat = NAN, lon = NAN;
    map_->lonlat_from_cells(c, &lon, &lat);
    char line[160];
    if (std::isfinite(lat))
      std::snprintf(line, sizeof line, "$%s,%llu,%.7f,%.7f,%.3f,%.3f\r\n", hold ? "AQHLD" : "AQWPT",
                    static_cast<unsigned long long>(seq_++), lat, lon, c.x, c.y);
    else
      std::snprintf(line, sizeof line, "$%s,%llu,,,%.3f,%.3f\r\n", hold ? "AQHLD" : "AQWPT",
                    static_cast<unsigned long long>(seq_++), c.x, c.y);
    if (::write(fd_.get(), line, std::strlen(line)) < 0) { /* an absent bridge must not stop the boat */ }
  }

 private:
  app::UniqueFd fd_;
  const LakeMap* map_;
  unsigned long long seq_ = 0;
};

}  // namespace

std::unique_ptr<PositionSource> make_position_source(const std::string& spec, const LakeMap& map) {
  if (spec.empty() || spec == "simulated") return nullptr;
  const auto f = split(spec, ':');
  if (f[0] == "gpsd")
    return std::make_unique<GpsdPosition>(f.size() > 1 ? f[1] : "127.0.0.1", f.size() > 2 ? f[2] : "2947", map);
  throw std::invalid_argument("unknown --position '" + spec + "' (simulated, gpsd[:HOST[:PORT]])");
}

std::unique_ptr<Sensor> make_sensor(const std::string& spec, const std::vector<const GroundTruth*>& truths,
                                    const MissionClock& clock, std::vector<std::string> fields) {
  if (spec.empty() || spec == "simulated") return std::make_unique<TruthsSensor>(truths);
  for (auto& f : fields)
    for (char& ch : f) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const auto c = spec.find(':');
  const std::string kind = spec.substr(0, c), arg = c == std::string::npos ? "" : spec.substr(c + 1);
  if (kind == "replay" && !arg.empty()) return std::make_unique<ReplaySensor>(arg, clock, fields);
  if (kind == "udp" && !arg.empty()) {
    const auto f = split(arg, ':');
    return std::make_unique<LineSensor>(
        app::open_udp(f.size() > 1 ? f[0] : "127.0.0.1", std::stoi(f.back()), true), fields);
  }
  if (kind == "serial" && !arg.empty()) {
    app::UniqueFd fd(::open(arg.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY));
    if (!fd) throw std::runtime_error("cannot open " + arg + ": " + std::strerror(errno));
    return std::make_unique<LineSensor>(std::move(fd), fields);
  }
  throw std::invalid_argument("unknown --sensor '" + spec + "' (simulated, replay:FILE, udp:[ADDR:]PORT, serial:DEVICE)");
}

std::unique_ptr<WaypointOutput> make_waypoint_output(const std::string& spec, const LakeMap& map) {
  if (spec.empty() || spec == "none") return nullptr;
  const auto f = split(spec, ':');
  if (f[0] == "udp" && f.size() == 3) return std::make_unique<LineWaypoints>(app::open_udp(f[1], std::stoi(f[2]), false), map);
  if (f[0] == "serial" && f.size() == 2) {
    app::UniqueFd fd(::open(f[1].c_str(), O_WRONLY | O_NOCTTY | O_NONBLOCK));
    if (!fd) throw std::runtime_error("cannot open " + f[1] + ": " + std::strerror(errno));
    return std::make_unique<LineWaypoints>(std::move(fd), map);
  }
  throw std::invalid_argument("unknown --waypoints '" + spec + "' (none, udp:HOST:PORT, serial:DEVICE)");
}

}  // namespace aquafel::vehicle
