#include "aquafel/io/formats.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "aquafel/io/geojson.hpp"

namespace aquafel::io {
namespace {
[[noreturn]] void fail(const std::string& source, int line, const std::string& what) {
  throw std::runtime_error(source + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::vector<double>> parse_grid(const std::string& text, const std::string& source,
                                             std::vector<int>* line_numbers = nullptr) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<double> row;
    std::stringstream ls(line);
    std::string cell;
    int col = 0;
    while (std::getline(ls, cell, ',')) {
      ++col;
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      while (end && (*end == ' ' || *end == '\t')) ++end;
      if (cell.empty() || end == cell.c_str() || (end && *end != '\0') || !std::isfinite(v))
        fail(source, n, "column " + std::to_string(col) + ": '" + cell + "' is not a number");
      row.push_back(v);
    }
    if (!rows.empty() && row.size() != rows[0].size())
      fail(source, n, "has " + std::to_string(row.size()) + " values, the first row has " +
                          std::to_string(rows[0].size()));
    rows.push_back(std::move(row));
    if (line_numbers) line_numbers->push_back(n);
  }
  if (rows.empty()) fail(source, n, "no data");
  return rows;
}
/// The integer member `key` of a JSON object, range-checked for T and >= `min` (nlohmann's
/// get<int>() silently wraps 4294967300 to 4, get<uint64_t>() wraps -1).
template <typename T>
T integer_member(const nlohmann::json& j, const char* key, T min, const std::string& source,
                 int line) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number_integer())
    fail(source, line, std::string("missing integer \"") + key + "\"");
  bool fits;
  if (it->is_number_unsigned()) {
    fits = it->get<std::uint64_t>() <= std::uint64_t(std::numeric_limits<T>::max());
  } else {
    const auto v = it->get<std::int64_t>();
    fits = v >= 0 ? std::uint64_t(v) <= std::uint64_t(std::numeric_limits<T>::max())
                  : std::is_signed_v<T> && v >= std::int64_t(std::numeric_limits<T>::min());
  }
  if (!fits || it->get<T>() < min)
    fail(source, line,
         std::string("\"") + key + "\" = " + it->dump() + " is out of range (" +
             std::to_string(min) + ".." + std::to_string(std::numeric_limits<T>::max()) + ")");
  return it->get<T>();
}
}  // namespace

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

LakeMap parse_occupancy_csv(const std::string& text, const std::string& source, double cell_size_m) {
  std::vector<int> lines;
  const auto rows = parse_grid(text, source, &lines);
  const int h = static_cast<int>(rows.size()), w = static_cast<int>(rows[0].size());
  std::vector<std::uint8_t> water(std::size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double v = rows[y][x];
      if (v != 0.0 && v != 1.0)
        fail(source, lines[y], "column " + std::to_string(x + 1) + ": occupancy must be 0 or 1");
      water[std::size_t(y) * w + x] = v == 1.0;
    }
  std::string name = source;
  const auto slash = name.find_last_of('/');
  if (slash != std::string::npos) name = name.substr(slash + 1);
  const auto dot = name.find_last_of('.');
  if (dot != std::string::npos) name = name.substr(0, dot);
  try {
    return LakeMap(w, h, std::move(water), cell_size_m, name);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(source + ": " + e.what());
  }
}

LakeMap load_occupancy_csv(const std::string& path, double cell_size_m) {
  return parse_occupancy_csv(read_file(path), path, cell_size_m);
}

LakeMap load_map(const std::string& path, double cell_size_m) {
  auto ends = [&](const std::string& s) {
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".csv")) return load_occupancy_csv(path, cell_size_m);
  if (ends(".geojson") || ends(".json")) return load_lake_geojson(path, cell_size_m);
  throw std::runtime_error(path + ": unknown map format (expected .csv or .geojson)");
}

std::vector<TruthRecord> parse_truths_jsonl(const std::string& text, const std::string& source) {
  std::vector<TruthRecord> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      fail(source, n, std::string("invalid JSON: ") + e.what());
    }
    TruthRecord r;
    r.line = n;
    try {
      if (!j.is_object()) fail(source, n, "expected a JSON object");
      if (!j.contains("peaks") || !j["peaks"].is_array() || j["peaks"].empty())
        fail(source, n, "missing non-empty array \"peaks\"");
      r.vehicles = integer_member<int>(j, "vehicles", 1, source, n);
      r.seed = integer_member<std::uint64_t>(j, "seed", 0, source, n);
      int k = 0;
      for (const auto& p : j["peaks"]) {
        for (const char* f : {"x", "y", "c"})
          if (!p.contains(f) || !p[f].is_number() || !std::isfinite(p[f].get<double>()))
            fail(source, n, "peak " + std::to_string(k) + ": missing numeric \"" + f + "\"");
        ShekelPeak pk{p["x"].get<double>(), p["y"].get<double>(), p["c"].get<double>()};
        if (!(pk.c > 0)) fail(source, n, "peak " + std::to_string(k) + ": \"c\" must be > 0");
        r.peaks.push_back(pk);
        ++k;
      }
      if (j.contains("water_min") && j["water_min"].is_number())
        r.water_min = j["water_min"].get<double>();
    } catch (const nlohmann::json::exception& e) {
      fail(source, n, e.what());
    }
    out.push_back(std::move(r));
  }
  if (out.empty()) throw std::runtime_error(source + ": no ground truth in the file");
  return out;
}

std::vector<TruthRecord> load_truths_jsonl(const std::string& path) {
  return parse_truths_jsonl(read_file(path), path);
}

GroundTruth load_truth_grid_csv(const std::string& path, const LakeMap& map) {
  const auto rows = parse_grid(read_file(path), path);
  if (int(rows.size()) != map.height() || int(rows[0].size()) != map.width())
    throw std::runtime_error(path + ": grid is " + std::to_string(rows[0].size()) + "x" +
                             std::to_string(rows.size()) + ", the map is " +
                             std::to_string(map.width()) + "x" + std::to_string(map.height()));
  std::vector<double> v;
  for (const auto& r : rows) v.insert(v.end(), r.begin(), r.end());
  return GroundTruth(map.width(), map.height(), std::move(v));
}

}  // namespace aquafel::io
