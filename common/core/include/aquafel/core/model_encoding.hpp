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
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace aquafel {

enum class ModelEncoding { kFloat64, kFloat32, kFloat16, kQ8, kQ8Delta };

/// The mission's choice (MissionConfig::model_coding): an encoding, optionally deflated (zlib) on
/// the wire. Spelled "f32", "f16", "q8", "q8-delta", "f64", with "+deflate" appended for deflate.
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
/// Bytes per value of an encoding's codes (q8-delta: 1).
std::size_t bytes_per_value(ModelEncoding e);
/// q8 and q8-delta: codes with a scale and offset.
inline bool quantized(ModelEncoding e) { return e == ModelEncoding::kQ8 || e == ModelEncoding::kQ8Delta; }

/// One grid's codes: `bytes` holds bytes_per_value(encoding) bytes per value, little-endian;
/// offset and scale are used by q8 / q8-delta only (0 otherwise).
struct EncodedGrid {
  ModelEncoding encoding = ModelEncoding::kFloat64;
  double offset = 0.0;
  double scale = 0.0;
  std::vector<std::uint8_t> bytes;
  std::size_t size() const { return bytes.size() / bytes_per_value(encoding); }
};

/// Encodes `values` (q8-delta quantizes them as given: the caller subtracts the reference).
/// Throws std::invalid_argument for q8 / q8-delta when a value is NaN or infinite (or max - min
/// overflows). A constant grid
/// gets scale 0 and every code 0; an empty grid, no bytes and offset = scale = 0.
EncodedGrid encode_grid(const std::vector<double>& values, ModelEncoding encoding);
/// The values of a grid's codes. Throws std::invalid_argument when the bytes do not hold a whole
/// number of values, or (for q8) when the scale or offset is not finite or the scale is negative.
std::vector<double> decode_grid(const EncodedGrid& grid);

/// IEEE 754 binary16 from a double, round to nearest even (NaN stays NaN, overflow -> inf).
std::uint16_t to_half(double x);
double from_half(std::uint16_t h);

}  // namespace aquafel
