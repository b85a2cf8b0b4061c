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

/// p8-delta's prediction of entry j from the entries before it: a + b - c (a -1 term is 0).
template <class T>
T predict(const std::vector<T>& d, const GridNeighbours& nb, std::size_t j) {
  const auto [a, b, c] = nb.at[j];
  return (a >= 0 ? d[a] : T{0}) + (b >= 0 ? d[b] : T{0}) - (c >= 0 ? d[c] : T{0});
}

constexpr int kP8Max = 127;
constexpr int kP8Zero = 128;
/// Levels stay within 2^52: exact as doubles and in int64, with room for a prediction's sum.
constexpr double kP8MaxLevel = 4503599627370496.0;

// p8-delta quantises each value to a level, round(value / step), and sends each level's error
// from its integer prediction: decoding adds integers, so node and server get the same levels on
// any machine, and value = step * level (one rounding) is within step / 2 of the node's value.
EncodedGrid encode_predictive(const std::vector<double>& v, const GridNeighbours* nb, double min_scale) {
  check_neighbours(nb, v.size(), "encode_grid");
  EncodedGrid g;
  g.encoding = ModelEncoding::kP8Delta;
  double worst = 0.0, largest = 0.0;  // the largest error of the exact values' prediction, and value
  for (std::size_t j = 0; j < v.size(); ++j) {
    if (!std::isfinite(v[j]))
      throw std::invalid_argument("encode_grid: p8-delta needs finite values (value " + std::to_string(j) + " is " +
                                  std::to_string(v[j]) + ")");
    worst = std::max(worst, std::abs(v[j] - predict(v, *nb, j)));
    largest = std::max(largest, std::abs(v[j]));
  }
  g.bytes.assign(v.size(), static_cast<std::uint8_t>(kP8Zero));
  if (worst == 0.0) return g;  // every value 0 (the first is predicted 0), or an empty grid
  if (!std::isfinite(worst)) throw std::invalid_argument("encode_grid: p8-delta cannot span the grid's values");
  // A level's prediction error exceeds the exact one (in steps) by at most 2: the rounding of the
  // level itself and of the three it is predicted from. So worst / 125 never needs more than 127.
  if (!(std::isfinite(min_scale) && min_scale >= 0))
    throw std::invalid_argument("encode_grid: p8-delta's least scale must be finite and >= 0");
  const double step = std::max({worst / (kP8Max - 2), largest / kP8MaxLevel, min_scale});
  std::vector<std::int64_t> level(v.size());
  for (std::size_t j = 0; j < v.size(); ++j) level[j] = static_cast<std::int64_t>(std::nearbyint(v[j] / step));
  for (std::size_t j = 0; j < v.size(); ++j) {
    const std::int64_t c = level[j] - predict(level, *nb, j);
    if (c < -kP8Max || c > kP8Max) throw std::logic_error("encode_grid: p8-delta code out of range");
    g.bytes[j] = static_cast<std::uint8_t>(kP8Zero + c);
  }
  g.scale = step;
  return g;
}

std::vector<double> decode_predictive(const EncodedGrid& g, const GridNeighbours* nb) {
  check_neighbours(nb, g.bytes.size(), "decode_grid");
  if (!std::isfinite(g.scale) || g.scale < 0 || g.offset != 0.0)
    throw std::invalid_argument("decode_grid: p8-delta needs a finite scale >= 0 and offset 0 (offset " +
                                std::to_string(g.offset) + ", scale " + std::to_string(g.scale) + ")");
  std::vector<std::int64_t> level(g.bytes.size());
  std::vector<double> d(g.bytes.size());
  for (std::size_t j = 0; j < d.size(); ++j) {
    const int c = static_cast<int>(g.bytes[j]) - kP8Zero;
    if (c < -kP8Max) throw std::invalid_argument("decode_grid: p8-delta code 0 at value " + std::to_string(j) + " (codes are 1..255)");
    level[j] = predict(level, *nb, j) + c;
    // Codes that no encoder makes could walk a level out of range: refuse them, and any value
    // that is not finite (a huge scale).
    d[j] = g.scale * static_cast<double>(level[j]);
    if (!(std::abs(static_cast<double>(level[j])) <= kP8MaxLevel) || !std::isfinite(d[j]))
      throw std::invalid_argument("decode_grid: p8-delta value " + std::to_string(j) + " is out of range");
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

EncodedGrid encode_grid(const std::vector<double>& values, ModelEncoding encoding, const GridNeighbours* neighbours,
                        double min_scale) {
  if (encoding == ModelEncoding::kP8Delta) return encode_predictive(values, neighbours, min_scale);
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
    const int l = at(-1, 0), u = at(0, -1), ul = at(-1, -1);
    if (l >= 0 && u >= 0 && ul >= 0) {
      nb.at[j] = {l, u, ul};  // the plane through the three
      continue;
    }
    // On a shore: the line through two cells in a row or a column, else the nearest cell before
    // it within 3 cells (a lobe's first cell: up-right, further along the row above, ...), else
    // the previous cell in the grid's order.
    const int ll = at(-2, 0), uu = at(0, -2);
    if (l >= 0 && ll >= 0) {
      nb.at[j] = {l, l, ll};
    } else if (u >= 0 && uu >= 0) {
      nb.at[j] = {u, u, uu};
    } else if (l >= 0 || u >= 0) {
      nb.at[j] = {l >= 0 ? l : u, -1, -1};
    } else {
      int best = -1, best_d2 = 0;
      for (int dy = -3; dy <= 0; ++dy)
        for (int dx = -3; dx <= 3; ++dx) {
          if (dy == 0 && dx >= 0) continue;  // only cells before this one in row order
          const int k = at(dx, dy), d2 = dx * dx + dy * dy;
          if (k >= 0 && (best < 0 || d2 < best_d2)) best = k, best_d2 = d2;
        }
      nb.at[j] = {best >= 0 ? best : static_cast<int>(j) - 1, -1, -1};
    }
  }
  return nb;
}

}  // namespace aquafel
