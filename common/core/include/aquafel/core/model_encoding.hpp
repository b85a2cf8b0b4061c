#pragma once
/// Compact encodings of a model grid (a zone model's mean or std on its cells). The zone node
/// applies the encoding's loss in the core (encode + decode), so the in-memory bus and DDS deliver
/// the same values; the DDS edge writes the codes kept here and may deflate them (lossless).
///
///   f64       8 B per value, exact.
///   f32       4 B, IEEE single (relative error <= 2^-24; |x| > 3.4e38 -> inf).
///   f16       2 B, IEEE half, round to nearest even (relative error <= 2^-11 for
///             6.1e-5 <= |x| <= 65504; smaller values are subnormal, larger are inf).
///   q8        1 B: value = offset + scale * code, code 0..255, offset = min, scale = (max - min)/255
///             per grid (error <= scale / 2). Finite values only.
///   q8-delta  q8 of the difference from the exploration model the server already has (the zone
///             node computes the same model from the same exploration data); the server adds it
///             back (MissionServer::on_zone_model).
///   p8-delta  the same difference, coded predictively in 1 B per value: each value becomes a
///             level, round(value / scale), and each level is predicted from the levels before it
///             on the lake's grid (left + above - above-left when all three are in the grid; on a
///             shore see GridNeighbours); the
///             prediction's error goes as a code c in -127..127 (byte c + 128). Decoding adds
///             integers (the same levels on every machine), value = scale * level: the error is
///             <= scale / 2 at every cell. scale = the largest error of the exact values'
///             prediction / 125 (a level's error exceeds it by at most 2 steps: roundings), or
///             more where levels would pass 2^52. A smooth model's prediction errors are far
///             smaller than its range:
///             on the paper's lake the step was 2-20x finer than q8-delta's, and q8-delta's step
///             cost the 4-vehicle peak error 13 % (docs/benchmarks.md). Decoding needs the cells'
///             places on the map (grid_neighbours): the server's core decodes it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace aquafel {

enum class ModelEncoding { kFloat64, kFloat32, kFloat16, kQ8, kQ8Delta, kP8Delta };

/// The mission's choice (MissionConfig::model_coding): an encoding, optionally deflated (zlib) on
/// the wire. Spelled "f32", "f16", "q8", "q8-delta", "p8-delta", "f64", with "+deflate" appended
/// for deflate.
struct ModelCoding {
  ModelEncoding encoding = ModelEncoding::kFloat32;
  bool deflate = false;
  bool operator==(const ModelCoding& o) const { return encoding == o.encoding && deflate == o.deflate; }
};

const char* to_string(ModelEncoding e);
std::string to_string(ModelCoding c);
bool parse_model_encoding(const std::string& s, ModelEncoding* out);
/// "q8", "q8-delta+deflate", ...; false (and *out untouched) for anything else.
bool parse_model_coding(const std::string& s, ModelCoding* out);
/// Bytes per value of an encoding's codes (q8, q8-delta, p8-delta: 1).
std::size_t bytes_per_value(ModelEncoding e);
/// q8, q8-delta and p8-delta: codes with a scale (and an offset: q8, q8-delta).
inline bool quantized(ModelEncoding e) {
  return e == ModelEncoding::kQ8 || e == ModelEncoding::kQ8Delta || e == ModelEncoding::kP8Delta;
}
/// q8-delta and p8-delta: the values are differences from the exploration model.
inline bool relative_encoding(ModelEncoding e) { return e == ModelEncoding::kQ8Delta || e == ModelEncoding::kP8Delta; }
/// p8-delta: the codes are prediction errors over the grid's cells (decoding needs their places).
inline bool predictive(ModelEncoding e) { return e == ModelEncoding::kP8Delta; }

/// What p8-delta predicts each value of a grid from: the positions {a, b, c} (in the grid's
/// order, each before the value's own) of cells whose levels give the prediction a + b - c (a -1
/// term is 0). grid_neighbours: the plane through the left, upper and upper-left cells; on a
/// shore the line through two cells to the left (2 left - left-left) or above, else the left or
/// upper cell, else the nearest earlier cell within 3 cells, else the previous cell.
struct GridNeighbours {
  std::vector<std::array<int, 3>> at;
};
class LakeMap;
/// The neighbours of a grid whose values lie on `cells` (water indices of `map`), in that order.
/// Throws std::out_of_range for a cell that is not a water index of the map.
GridNeighbours grid_neighbours(const LakeMap& map, const std::vector<int>& cells);

/// One grid's codes: `bytes` holds bytes_per_value(encoding) bytes per value, little-endian;
/// offset and scale are used by q8 / q8-delta, the scale by p8-delta (0 otherwise).
struct EncodedGrid {
  ModelEncoding encoding = ModelEncoding::kFloat64;
  double offset = 0.0;
  double scale = 0.0;
  std::vector<std::uint8_t> bytes;
  std::size_t size() const { return bytes.size() / bytes_per_value(encoding); }
};

/// Encodes `values` (q8-delta and p8-delta code them as given: the caller subtracts the
/// reference). Throws std::invalid_argument for q8 / q8-delta / p8-delta when a value is NaN or
/// infinite (or max - min overflows). A constant q8 grid gets scale 0 and every code 0; an empty
/// grid, no bytes and offset = scale = 0. p8-delta needs `neighbours` (of the same size as
/// `values`; std::invalid_argument otherwise); an all-zero grid gets scale 0.
/// `min_scale` (p8-delta): no finer step than this (a grid whose precision matters less).
EncodedGrid encode_grid(const std::vector<double>& values, ModelEncoding encoding,
                        const GridNeighbours* neighbours = nullptr, double min_scale = 0.0);
/// The values of a grid's codes. Throws std::invalid_argument when the bytes do not hold a whole
/// number of values, or (for q8) when the scale or offset is not finite or the scale is negative.
/// p8-delta needs `neighbours` of the grid's size, offset 0 and codes 1..255, and refuses codes
/// whose levels or values leave the range (std::invalid_argument).
std::vector<double> decode_grid(const EncodedGrid& grid, const GridNeighbours* neighbours = nullptr);

/// IEEE 754 binary16 from a double, round to nearest even (NaN stays NaN, overflow -> inf).
std::uint16_t to_half(double x);
double from_half(std::uint16_t h);

}  // namespace aquafel
