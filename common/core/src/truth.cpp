#include "aquafel/core/truth.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace aquafel {

GroundTruth::GroundTruth(int width, int height, std::vector<double> values)
    : width_(width), height_(height), values_(std::move(values)) {
  if (width_ <= 0 || height_ <= 0 || values_.size() != std::size_t(width_) * height_)
    throw std::invalid_argument("ground truth: " + std::to_string(values_.size()) +
                                " values for a " + std::to_string(width_) + "x" +
                                std::to_string(height_) + " grid");
}

std::vector<double> GroundTruth::on_water(const LakeMap& map) const {
  std::vector<double> out;
  out.reserve(map.num_water());
  for (Cell c : map.water_cells()) out.push_back(at(c));
  return out;
}

double GroundTruth::water_min(const LakeMap& map) const {
  double m = 1e300;
  for (Cell c : map.water_cells()) m = std::min(m, at(c));
  return m;
}

namespace {
double shekel(const std::vector<ShekelPeak>& peaks, double x, double y) {
  double s = 0.0;
  for (const auto& p : peaks) {
    const double dx = x - p.x, dy = y - p.y;
    s += 1.0 / (p.c + dx * dx + dy * dy);
  }
  return s;
}
}  // namespace

GroundTruth shekel_truth(const LakeMap& map, const std::vector<ShekelPeak>& peaks, Vec2 drift) {
  if (peaks.empty()) throw std::invalid_argument("ground truth: no peak given");
  if (!std::isfinite(drift.x) || !std::isfinite(drift.y)) throw std::invalid_argument("ground truth: the drift is not finite");
  const int w = map.width(), h = map.height();
  std::vector<double> f(std::size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f[std::size_t(y) * w + x] = shekel(peaks, x, y);
  const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
  const double fmin = *lo, range = *hi - *lo;
  if (!(range > 0)) throw std::invalid_argument("ground truth: the Shekel field is constant");
  for (double& v : f) v = (v - fmin) / range;
  GroundTruth t(w, h, std::move(f));
  t.peaks_ = peaks;
  t.fmin_ = fmin;
  t.range_ = range;
  t.drift_ = drift;
  return t;
}

Vec2 drift_velocity(double speed_mps, double heading_deg, double boat_speed_mps) {
  if (!(boat_speed_mps > 0)) throw std::invalid_argument("drift: the boats' speed must be > 0");
  if (!(speed_mps >= 0) || !std::isfinite(speed_mps)) throw std::invalid_argument("drift: speed_mps must be >= 0");
  const double a = heading_deg * M_PI / 180.0, r = speed_mps / boat_speed_mps;
  return {r * std::sin(a), -r * std::cos(a)};
}

double GroundTruth::shekel_at(Cell c, double clock) const {
  return (shekel(peaks_, c.x - drift_.x * clock, c.y - drift_.y * clock) - fmin_) / range_;
}

double GroundTruth::sample_at(Vec2 p, double clock) const {
  if (!drifting()) return sample(p);
  const Cell c = cell_of(p);
  if (c.x < 0 || c.y < 0 || c.x >= width_ || c.y >= height_) return 0.0;
  return shekel_at(c, clock);
}

GroundTruth GroundTruth::at_clock(double clock) const {
  if (!drifting()) return *this;
  std::vector<double> f(values_.size());
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) f[std::size_t(y) * width_ + x] = shekel_at({x, y}, clock);
  return GroundTruth(width_, height_, std::move(f));
}

std::vector<std::string> TruthGeneratorConfig::validate() const {
  std::vector<std::string> p;
  if (vehicles < 1) p.push_back("truth.vehicles must be >= 1");
  if (!(c_min > 0) || !(c_max > c_min)) p.push_back("truth: need 0 < c_min < c_max");
  if (!(inlet_radius > 0)) p.push_back("truth.inlet_radius must be > 0");
  return p;
}

std::vector<ShekelPeak> generate_peaks(const LakeMap& map, const TruthGeneratorConfig& cfg) {
  auto problems = cfg.validate();
  if (!problems.empty()) throw std::invalid_argument(join_problems(problems));
  std::vector<const NamedPoint*> inlets;
  if (cfg.inlets.empty()) {
    for (const auto& p : map.points()) inlets.push_back(&p);
  } else {
    for (const auto& name : cfg.inlets) {
      const NamedPoint* p = map.point(name);
      if (!p) throw std::invalid_argument("truth: map '" + map.name() + "' has no point '" + name + "'");
      inlets.push_back(p);
    }
  }
  if (inlets.empty())
    throw std::invalid_argument("truth: map '" + map.name() +
                                "' has no named inlet to place peaks near; give explicit peaks");
  // Inlet zones: water cells within the radius, each cell to the first inlet that covers it.
  std::vector<std::vector<Cell>> zones(inlets.size());
  for (Cell c : map.water_cells())
    for (std::size_t z = 0; z < inlets.size(); ++z)
      if (distance(Vec2{double(c.x), double(c.y)}, inlets[z]->position) <= cfg.inlet_radius) {
        zones[z].push_back(c);
        break;
      }
  for (std::size_t z = 0; z < zones.size(); ++z)
    if (zones[z].empty())
      throw std::invalid_argument("truth: no water within " + std::to_string(cfg.inlet_radius) +
                                  " cells of inlet '" + inlets[z]->name + "'");
  std::mt19937_64 rng(cfg.seed);
  const int v = cfg.vehicles;
  int m = 2;
  if (v > 2) {
    const int hi = cfg.peaks_up_to_fleet_size ? v : v - 1;
    m = std::uniform_int_distribution<int>(2, std::max(2, hi))(rng);
  }
  std::vector<int> zone_of_peak;
  const int nz = static_cast<int>(zones.size());
  if (v <= 4 && m > nz)
    throw std::invalid_argument("truth: " + std::to_string(m) + " peaks need distinct inlets but map '" +
                                map.name() + "' has " + std::to_string(nz));
  if (v <= 4) {  // distinct inlets for small fleets (as the authors' generator)
    std::vector<int> order(nz);
    for (int i = 0; i < nz; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    zone_of_peak.assign(order.begin(), order.begin() + m);
  } else {
    std::uniform_int_distribution<int> pick(0, nz - 1);
    for (int i = 0; i < m; ++i) zone_of_peak.push_back(pick(rng));
  }
  std::uniform_real_distribution<double> uc(cfg.c_min, cfg.c_max);
  std::vector<ShekelPeak> peaks;
  for (int i = 0; i < m; ++i) {
    const auto& cells = zones[zone_of_peak[i]];
    const Cell c = cells[std::uniform_int_distribution<std::size_t>(0, cells.size() - 1)(rng)];
    peaks.push_back({double(c.x), double(c.y), uc(rng)});
  }
  return peaks;
}

}  // namespace aquafel
