// Colour tables (compact anchor lists, linearly interpolated) and tick-label formatting.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "draw.hpp"

namespace aquafel::render::detail {
namespace {

constexpr Rgb hex(unsigned v) {
  return {double((v >> 16) & 0xFFu) / 255.0, double((v >> 8) & 0xFFu) / 255.0,
          double(v & 0xFFu) / 255.0};
}

// Ten equally spaced samples (t = 0, 1/9, ..., 1) of matplotlib's maps.
constexpr std::array<Rgb, 10> kViridis = {hex(0x440154), hex(0x482878), hex(0x3E4A89),
                                          hex(0x31688E), hex(0x26828E), hex(0x1F9E89),
                                          hex(0x35B779), hex(0x6DCD59), hex(0xB4DE2C),
                                          hex(0xFDE725)};
constexpr std::array<Rgb, 10> kMagma = {hex(0x000004), hex(0x180F3E), hex(0x451077),
                                        hex(0x721F81), hex(0x9F2F7F), hex(0xCD4071),
                                        hex(0xF1605D), hex(0xFD9567), hex(0xFEC98D),
                                        hex(0xFCFDBF)};
constexpr std::array<Rgb, 10> kCividis = {hex(0x00204D), hex(0x00336F), hex(0x39486B),
                                          hex(0x575C6D), hex(0x707173), hex(0x8A8779),
                                          hex(0xA69D75), hex(0xC4B56C), hex(0xE4CF5B),
                                          hex(0xFFEA46)};
// Green (lowest priority) -> yellow -> red (highest).
constexpr std::array<Rgb, 5> kPriority = {hex(0x1A9641), hex(0xA6D96A), hex(0xFFD92F),
                                          hex(0xF46D43), hex(0xC81E1E)};
// Vehicle colours: saturated, distinct from each other and from the dark/yellow ends of the maps
// (every line also gets a dark halo).
constexpr std::array<Rgb, 8> kTracks = {hex(0xFF7F0E), hex(0x00E5FF), hex(0xFF3DD8),
                                        hex(0xFFFFFF), hex(0x2F6BFF), hex(0xB8FF3D),
                                        hex(0xE6194B), hex(0xA05A2C)};

template <std::size_t N>
Rgb interpolate(const std::array<Rgb, N>& table, double t) {
  if (!(t > 0.0)) return table.front();  // also NaN
  if (t >= 1.0) return table.back();
  const double pos = t * double(N - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - double(i);
  const Rgb& a = table[i];
  const Rgb& b = table[std::min(i + 1, N - 1)];
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

}  // namespace

Rgb colormap_rgb(Colormap cm, double t) {
  switch (cm) {
    case Colormap::kMagma:
      return interpolate(kMagma, t);
    case Colormap::kCividis:
      return interpolate(kCividis, t);
    case Colormap::kViridis:
      break;
  }
  return interpolate(kViridis, t);
}

Rgb priority_rgb(double t) { return interpolate(kPriority, t); }

Rgb track_rgb(std::size_t i) { return kTracks[i % kTracks.size()]; }

std::string format_number(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

std::vector<std::string> format_ticks(const std::vector<double>& values, double span) {
  const double tolerance = 0.01 * std::fabs(span);
  // Round to a quantum well below the tick spacing first, so that e.g. 6.9e-07 on a 0..1 bar
  // reads "0".
  const double quantum =
      tolerance > 0.0 ? std::pow(10.0, std::floor(std::log10(tolerance))) : 0.0;
  std::vector<double> rounded = values;
  if (quantum > 0.0) {
    for (double& v : rounded) v = std::round(v / quantum) * quantum;
  }
  std::vector<std::string> out(values.size());
  for (int digits = 2; digits <= 8; ++digits) {
    bool good = true;
    for (std::size_t i = 0; i < values.size(); ++i) {
      out[i] = format_number(rounded[i], digits);
      if (std::fabs(std::strtod(out[i].c_str(), nullptr) - values[i]) > tolerance) good = false;
    }
    if (good) break;
  }
  return out;
}

}  // namespace aquafel::render::detail
