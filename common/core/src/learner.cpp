#include "aquafel/core/learner.hpp"

namespace aquafel {
namespace {
std::vector<Cell> cells_of(const LakeMap& map, const std::vector<int>& idx) {
  std::vector<Cell> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(map.water_cells()[i]);
  return out;
}
int argmax(const std::vector<double>& v) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(v.size()); ++i)
    if (v[i] > v[best]) best = i;
  return best;
}
}  // namespace

Learner::Learner(const LakeMap& map, GpConfig gp, std::vector<int> region)
    : map_(&map),
      gp_(gp),
      region_(std::move(region)),
      region_query_(cells_of(map, region_)),
      lake_query_(map.water_cells()) {}

void Learner::add(const Sample& s) { gp_.add(s.cell(), s.value); }

double Learner::add_and_fit(const Sample& s) {
  gp_.add(s.cell(), s.value);
  const FitSummary f = gp_.fit();
  ++fits_;
  evaluations_ += f.evaluations;
  return gp_.length_scale();
}

Learner::Maxima Learner::update_maxima() {
  GpQuery& q = region_.empty() ? lake_query_ : region_query_;
  std::vector<double> mean(q.size()), sd(q.size());
  gp_.predict(q, mean.data(), sd.data());
  Maxima m;
  const int a = argmax(mean), b = argmax(sd);
  m.max_mean = region_.empty() ? a : region_[a];
  m.max_uncertainty = region_.empty() ? b : region_[b];
  return m;
}

std::vector<Learner::Maxima> Learner::maxima_per_region(
    const std::vector<std::vector<int>>& regions) {
  std::vector<double> mean, sd;
  predict_lake(mean, sd);
  std::vector<Maxima> out;
  for (const auto& r : regions) {
    Maxima m;
    for (int i : r) {
      if (m.max_mean < 0 || mean[i] > mean[m.max_mean]) m.max_mean = i;
      if (m.max_uncertainty < 0 || sd[i] > sd[m.max_uncertainty]) m.max_uncertainty = i;
    }
    out.push_back(m);
  }
  return out;
}

void Learner::predict_lake(std::vector<double>& mean, std::vector<double>& stddev) {
  mean.resize(lake_query_.size());
  stddev.resize(lake_query_.size());
  gp_.predict(lake_query_, mean.data(), stddev.data());
}

void Learner::predict_cells(const std::vector<int>& cells, std::vector<double>& mean,
                            std::vector<double>& stddev) {
  if (cells.size() == map_->water_cells().size()) return predict_lake(mean, stddev);
  GpQuery q(cells_of(*map_, cells));
  mean.resize(q.size());
  stddev.resize(q.size());
  gp_.predict(q, mean.data(), stddev.data());
}

std::vector<double> Learner::mean_on_lake() const {
  std::vector<double> mean(map_->num_water());
  gp_.predict_mean(map_->water_cells(), mean.data());
  return mean;
}

}  // namespace aquafel
