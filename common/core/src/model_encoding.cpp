#include "aquafel/core/model_encoding.hpp"

#include "aquafel/core/map.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace aquafel {
namespace {

constexpr const char* kDeflateSuffix = "+deflate";

template <class T>
void put_le(std::vector<std::uint8_t>& out, T bits) {
  for (std::size_t b = 0; b < sizeof(T); ++b) out.push_back(static_cast<std::uint8_t>(bits >> (8 * b)));
}

template <class T>
T get_le(const std::uint8_t* p) {
  T bits = 0;
  for (std::size_t b = 0; b < sizeof(T); ++b) bits |= static_cast<T>(static_cast<T>(p[b]) << (8 * b));
  return bits;
}

template <class To, class From>
To bits_of(From x) {
  static_assert(sizeof(To) == sizeof(From));
  To t;
  std::memcpy(&t, &x, sizeof(t));
  return t;
}


// ---- p8-delta -------------------------------------------------------------------------------

void check_neighbours(const GridNeighbours* nb, std::size_t n, const char* what) {
  if (!nb) throw std::invalid_argument(std::string(what) + ": p8-delta needs the grid's cells on the map (grid_neighbours)");
  if (nb->at.size() != n)
    throw std::invalid_argument(std::string(what) + ": p8-delta neighbours of " + std::to_string(nb->at.size()) +
                                " cells for a grid of " + std::to_string(n));
  for (std::size_t j = 0; j < n; ++j)
    for (int k : nb->at[j])
      if (k >= static_cast<int>(j) || k < -1)
        throw std::invalid_argument(std::string(what) + ": p8-delta neighbour " + std::to_string(k) + " of value " +
                                    std::to_string(j) + " does not come before it");
}

/// p8-delta's prediction of value j from the values decoded before it.
double predict(const std::vector<double>& d, const GridNeighbours& nb, std::size_t j) {
  const auto [l, u, ul] = nb.at[j];
  if (l >= 0 && u >= 0 && ul >= 0) return d[l] + d[u] - d[ul];
  if (l >= 0) return d[l];
  if (u >= 0) return d[u];
  return j > 0 ? d[j - 1] : 0.0;
}

constexpr int kP8Max = 127;
constexpr int kP8Zero = 128;

/// Closed-loop coding at `step`: false if a prediction error needed a code beyond +-127.
bool code_predictive(const std::vector<double>& v, const GridNeighbours& nb, double step, std::vector<std::uint8_t>& out) {
  out.assign(v.size(), static_cast<std::uint8_t>(kP8Zero));
  std::vector<double> d(v.size());
  for (std::size_t j = 0; j < v.size(); ++j) {
    const double p = predict(d, nb, j);
    const double c = step > 0 ? std::nearbyint((v[j] - p) / step) : 0.0;
    if (!(std::abs(c) <= kP8Max)) return false;
    out[j] = static_cast<std::uint8_t>(kP8Zero + static_cast<int>(c));
    d[j] = p + step * c;
  }
  return true;
}

EncodedGrid encode_predictive(const std::vector<double>& v, const GridNeighbours* nb) {
  check_neighbours(nb, v.size(), "encode_grid");
  EncodedGrid g;
  g.encoding = ModelEncoding::kP8Delta;
  double worst = 0.0;  // the largest prediction error from the exact values
  for (std::size_t j = 0; j < v.size(); ++j) {
    if (!std::isfinite(v[j]))
      throw std::invalid_argument("encode_grid: p8-delta needs finite values (value " + std::to_string(j) + " is " +
                                  std::to_string(v[j]) + ")");
    worst = std::max(worst, std::abs(v[j] - predict(v, *nb, j)));
  }
  if (!std::isfinite(worst)) throw std::invalid_argument("encode_grid: p8-delta cannot span the grid's values");
  if (worst == 0.0) {  // a constant (or empty) grid: every code 0
    g.bytes.assign(v.size(), static_cast<std::uint8_t>(kP8Zero));
    return g;
  }
  // The decoded values feed the predictions, so an error can exceed the exact one by a few steps:
  // grow the step until no code clips (each value then within step / 2).
  double step = worst / kP8Max;
  for (int tries = 0; !code_predictive(v, *nb, step, g.bytes); ++tries) {
    if (tries == 60) throw std::invalid_argument("encode_grid: p8-delta found no step that codes the grid");
    step *= 1.25;
  }
  g.scale = step;
  return g;
}

std::vector<double> decode_predictive(const EncodedGrid& g, const GridNeighbours* nb) {
  check_neighbours(nb, g.bytes.size(), "decode_grid");
  if (!std::isfinite(g.scale) || g.scale < 0 || g.offset != 0.0)
    throw std::invalid_argument("decode_grid: p8-delta needs a finite scale >= 0 and offset 0 (offset " +
                                std::to_string(g.offset) + ", scale " + std::to_string(g.scale) + ")");
  std::vector<double> d(g.bytes.size());
  for (std::size_t j = 0; j < d.size(); ++j) {
    const int c = static_cast<int>(g.bytes[j]) - kP8Zero;
    if (c < -kP8Max) throw std::invalid_argument("decode_grid: p8-delta code 0 at value " + std::to_string(j) + " (codes are 1..255)");
    d[j] = predict(d, *nb, j) + g.scale * c;
  }
  return d;
}

}  // namespace

const char* to_string(ModelEncoding e) {
  switch (e) {
    case ModelEncoding::kFloat64: return "f64";
    case ModelEncoding::kFloat32: return "f32";
    case ModelEncoding::kFloat16: return "f16";
    case ModelEncoding::kQ8: return "q8";
    case ModelEncoding::kQ8Delta: return "q8-delta";
    case ModelEncoding::kP8Delta: return "p8-delta";
  }
  return "?";
}

std::string to_string(ModelCoding c) { return std::string(to_string(c.encoding)) + (c.deflate ? kDeflateSuffix : ""); }

bool parse_model_encoding(const std::string& s, ModelEncoding* out) {
  for (ModelEncoding e : {ModelEncoding::kFloat64, ModelEncoding::kFloat32, ModelEncoding::kFloat16,
                          ModelEncoding::kQ8, ModelEncoding::kQ8Delta, ModelEncoding::kP8Delta})
    if (s == to_string(e)) {
      *out = e;
      return true;
    }
  return false;
}

bool parse_model_coding(const std::string& s, ModelCoding* out) {
  const std::string suffix = kDeflateSuffix;
  const bool deflate = s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
  ModelEncoding e;
  if (!parse_model_encoding(deflate ? s.substr(0, s.size() - suffix.size()) : s, &e)) return false;
  *out = ModelCoding{e, deflate};
  return true;
}

std::size_t bytes_per_value(ModelEncoding e) {
  switch (e) {
    case ModelEncoding::kFloat64: return 8;
    case ModelEncoding::kFloat32: return 4;
    case ModelEncoding::kFloat16: return 2;
    case ModelEncoding::kQ8:
    case ModelEncoding::kQ8Delta:
    case ModelEncoding::kP8Delta: return 1;
  }
  return 1;
}

std::uint16_t to_half(double x) {
  const auto bits = bits_of<std::uint64_t>(x);
  const auto sign = static_cast<std::uint16_t>((bits >> 48) & 0x8000u);
  const int exp = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t mant = bits & ((std::uint64_t{1} << 52) - 1);
  if (exp == 0x7ff) return static_cast<std::uint16_t>(sign | (mant ? 0x7e00u : 0x7c00u));
  if (exp == 0) return sign;  // zero, or a double subnormal (< 2^-1022): rounds to zero
  const int e = exp - 1023;
  if (e > 15) return static_cast<std::uint16_t>(sign | 0x7c00u);
  // Round the 53-bit significand m = 1.mant to a code of `keep` bits: code = m >> shift, to
  // nearest, ties to even. A carry into the next binade lands on the right bit pattern.
  const std::uint64_t m = (std::uint64_t{1} << 52) | mant;
  auto round_shift = [](std::uint64_t v, int shift) -> std::uint64_t {
    if (shift >= 64) return 0;
    std::uint64_t q = v >> shift;
    const std::uint64_t rem = v & ((std::uint64_t{1} << shift) - 1), half = std::uint64_t{1} << (shift - 1);
    if (rem > half || (rem == half && (q & 1))) ++q;
    return q;
  };
  if (e >= -14) {  // normal half: exponent e + 15, 10 fraction bits
    const std::uint64_t q = round_shift(m, 42);  // 11 bits incl. the implicit one, or 2^11 on carry
    const std::uint64_t he = static_cast<std::uint64_t>(e + 15) + (q >> 11);
    if (he >= 31) return static_cast<std::uint16_t>(sign | 0x7c00u);
    return static_cast<std::uint16_t>(sign | (he << 10) | (q & 0x3ffu));
  }
  // Subnormal half: code = value / 2^-24 = m * 2^(e - 28); 0x400 on carry is the smallest normal.
  return static_cast<std::uint16_t>(sign | round_shift(m, 28 - e));
}

double from_half(std::uint16_t h) {
  const double sign = (h & 0x8000u) ? -1.0 : 1.0;
  const int exp = (h >> 10) & 0x1f;
  const int mant = h & 0x3ff;
  if (exp == 0) return sign * std::ldexp(static_cast<double>(mant), -24);
  if (exp == 31) return mant ? std::numeric_limits<double>::quiet_NaN() : sign * std::numeric_limits<double>::infinity();
  return sign * std::ldexp(static_cast<double>(1024 + mant), exp - 25);
}

EncodedGrid encode_grid(const std::vector<double>& values, ModelEncoding encoding, const GridNeighbours* neighbours) {
  if (encoding == ModelEncoding::kP8Delta) return encode_predictive(values, neighbours);
  EncodedGrid g;
  g.encoding = encoding;
  g.bytes.reserve(values.size() * bytes_per_value(encoding));
  switch (encoding) {
    case ModelEncoding::kFloat64:
      for (double v : values) put_le(g.bytes, bits_of<std::uint64_t>(v));
      return g;
    case ModelEncoding::kFloat32:
      // The cast rounds to nearest (even); beyond float's range it is inf, as before.
      for (double v : values) {
        const float f = std::isnan(v)                               ? std::numeric_limits<float>::quiet_NaN()
                        : v > std::numeric_limits<float>::max()  ? std::numeric_limits<float>::infinity()
                        : v < -std::numeric_limits<float>::max() ? -std::numeric_limits<float>::infinity()
                                                                  : static_cast<float>(v);
        put_le(g.bytes, bits_of<std::uint32_t>(f));
      }
      return g;
    case ModelEncoding::kFloat16:
      for (double v : values) put_le(g.bytes, to_half(v));
      return g;
    case ModelEncoding::kQ8:
    case ModelEncoding::kQ8Delta:
    case ModelEncoding::kP8Delta: break;
  }
  if (values.empty()) return g;
  double lo = values[0], hi = values[0];
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (!std::isfinite(v))
      throw std::invalid_argument(std::string("encode_grid: ") + to_string(encoding) + " needs finite values (value " +
                                  std::to_string(i) + " is " + std::to_string(v) + ")");
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!std::isfinite(hi - lo))
    throw std::invalid_argument(std::string("encode_grid: ") + to_string(encoding) + " cannot span the range [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  g.offset = lo;
  g.scale = (hi - lo) / 255.0;
  for (double v : values) {
    double c = g.scale > 0 ? std::nearbyint((v - lo) / g.scale) : 0.0;
    if (!(c >= 0.0)) c = 0.0;
    if (c > 255.0) c = 255.0;
    g.bytes.push_back(static_cast<std::uint8_t>(c));
  }
  return g;
}

std::vector<double> decode_grid(const EncodedGrid& g, const GridNeighbours* neighbours) {
  const std::size_t w = bytes_per_value(g.encoding);
  if (g.bytes.size() % w != 0)
    throw std::invalid_argument(std::string("decode_grid: ") + std::to_string(g.bytes.size()) + " bytes are not whole " +
                                to_string(g.encoding) + " values");
  const std::size_t n = g.bytes.size() / w;
  std::vector<double> v(n);
  const std::uint8_t* p = g.bytes.data();
  switch (g.encoding) {
    case ModelEncoding::kFloat64:
      for (std::size_t i = 0; i < n; ++i) v[i] = bits_of<double>(get_le<std::uint64_t>(p + 8 * i));
      return v;
    case ModelEncoding::kFloat32:
      for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<double>(bits_of<float>(get_le<std::uint32_t>(p + 4 * i)));
      return v;
    case ModelEncoding::kFloat16:
      for (std::size_t i = 0; i < n; ++i) v[i] = from_half(get_le<std::uint16_t>(p + 2 * i));
      return v;
    case ModelEncoding::kQ8:
    case ModelEncoding::kQ8Delta: break;
    case ModelEncoding::kP8Delta: return decode_predictive(g, neighbours);
  }
  if (!std::isfinite(g.offset) || !std::isfinite(g.scale) || g.scale < 0)
    throw std::invalid_argument("decode_grid: q8 needs a finite offset and a finite scale >= 0 (offset " +
                                std::to_string(g.offset) + ", scale " + std::to_string(g.scale) + ")");
  for (std::size_t i = 0; i < n; ++i) v[i] = g.offset + g.scale * static_cast<double>(p[i]);
  return v;
}

}  // namespace aquafel

namespace aquafel {

GridNeighbours grid_neighbours(const LakeMap& map, const std::vector<int>& cells) {
  std::vector<int> position(static_cast<std::size_t>(map.num_water()), -1);
  for (std::size_t j = 0; j < cells.size(); ++j) {
    if (cells[j] < 0 || cells[j] >= map.num_water())
      throw std::out_of_range("grid_neighbours: cell " + std::to_string(cells[j]) + " is not a water cell of the map");
    position[static_cast<std::size_t>(cells[j])] = static_cast<int>(j);
  }
  GridNeighbours nb;
  nb.at.resize(cells.size());
  const auto& wc = map.water_cells();
  for (std::size_t j = 0; j < cells.size(); ++j) {
    const Cell c = wc[static_cast<std::size_t>(cells[j])];
    auto at = [&](int dx, int dy) {
      const int w = map.water_index(Cell{c.x + dx, c.y + dy});
      const int k = w >= 0 ? position[static_cast<std::size_t>(w)] : -1;
      return k < static_cast<int>(j) ? k : -1;
    };
    nb.at[j] = {at(-1, 0), at(0, -1), at(-1, -1)};
  }
  return nb;
}

}  // namespace aquafel
