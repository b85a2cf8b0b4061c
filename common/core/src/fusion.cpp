#include "aquafel/core/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aquafel {

ZoneModel parameter_model(const ZoneModel& z, int k) {
  ZoneModel out = z;
  out.extra.clear();
  if (k == 0) return out;
  if (k < 1 || static_cast<std::size_t>(k) > z.extra.size())
    throw std::invalid_argument("zone " + std::to_string(z.zone) + " has no model of parameter " + std::to_string(k));
  const ModelLayer& l = z.extra[static_cast<std::size_t>(k - 1)];
  out.mean = l.mean;
  out.stddev = l.stddev;
  out.mean_code = l.mean_code;
  out.std_code = l.std_code;
  return out;
}

void fuse_models(FusionMode mode, const std::vector<ZoneModel>& zones, std::vector<double>& mean,
                 std::vector<double>& stddev, double floor) {
  const std::size_t n = mean.size();
  if (stddev.size() != n) throw std::invalid_argument("fuse_models: mean/std sizes differ");
  for (const auto& z : zones)
    if (z.relative)
      throw std::invalid_argument("fuse_models: zone " + std::to_string(z.zone) +
                                  " holds differences from the exploration model (q8-delta): resolve it first");
  for (const auto& z : zones)
    if (z.mean.size() != z.cells.size() || z.stddev.size() != z.cells.size())
      throw std::invalid_argument("fuse_models: zone " + std::to_string(z.zone) +
                                  " has inconsistent sizes");
  if (mode == FusionMode::kReplace) {
    for (const auto& z : zones)
      for (std::size_t j = 0; j < z.cells.size(); ++j) {
        mean.at(z.cells[j]) = z.mean[j];
        stddev.at(z.cells[j]) = z.stddev[j];
      }
    return;
  }
  std::vector<double> prec(n), eta(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v0 = std::max(stddev[i] * stddev[i], floor);
    prec[i] = 1.0 / v0;
    eta[i] = mean[i] / v0;
  }
  const std::vector<double> prec0 = prec, eta0 = eta;
  for (const auto& z : zones)
    for (std::size_t j = 0; j < z.cells.size(); ++j) {
      const int i = z.cells[j];
      const double vk = std::max(z.stddev[j] * z.stddev[j], floor);
      // An expert only adds information where it is more confident than the shared prior; with
      // its own fitted length-scale a zone model can be vaguer far from its data: skip it there.
      const double gain = 1.0 / vk - prec0.at(i);
      if (!(gain > 0)) continue;
      double b = 1.0;
      if (mode == FusionMode::kRobustBcm)
        b = std::clamp(0.5 * std::log(1.0 / (prec0[i] * vk)), 0.0, 1.0);
      prec[i] += b * gain;
      eta[i] += b * (z.mean[j] / vk - eta0[i]);
    }
  for (std::size_t i = 0; i < n; ++i) {
    const double p = prec[i];  // >= prec0[i] > 0: every term added is positive
    mean[i] = eta[i] / p;
    stddev[i] = std::sqrt(1.0 / p);
  }
}

const char* to_string(FusionMode m) {
  switch (m) {
    case FusionMode::kReplace: return "replace";
    case FusionMode::kBcm: return "bcm";
    case FusionMode::kRobustBcm: return "rbcm";
  }
  return "?";
}

bool parse_fusion_mode(const std::string& s, FusionMode* out) {
  if (s == "replace") *out = FusionMode::kReplace;
  else if (s == "bcm") *out = FusionMode::kBcm;
  else if (s == "rbcm") *out = FusionMode::kRobustBcm;
  else return false;
  return true;
}

}  // namespace aquafel
