#pragma once
/// File formats: occupancy-grid CSV, ground-truth JSONL / grid CSV. Every parse error is a
/// std::runtime_error naming the file and line.
#include <string>
#include <vector>

#include "aquafel/core/map.hpp"
#include "aquafel/core/truth.hpp"

namespace aquafel::io {

/// Occupancy grid CSV: one line per row y (top line = y 0), comma-separated 0/1 per column x,
/// 1 = water. All lines must have the same number of values.
LakeMap parse_occupancy_csv(const std::string& text, const std::string& source,
                            double cell_size_m = 100.0);
LakeMap load_occupancy_csv(const std::string& path, double cell_size_m = 100.0);
/// A map by file extension: .csv (occupancy grid) or .geojson/.json (outline, rasterised).
LakeMap load_map(const std::string& path, double cell_size_m = 100.0);

/// One ground truth of a JSONL file: {"vehicles", "seed", "peaks": [{"x","y","c"}], "water_min"?}
struct TruthRecord {
  int vehicles = 0;
  std::uint64_t seed = 0;
  std::vector<ShekelPeak> peaks;
  double water_min = -1.0;  ///< check value when present, else -1
  int line = 0;
};
std::vector<TruthRecord> parse_truths_jsonl(const std::string& text, const std::string& source);
std::vector<TruthRecord> load_truths_jsonl(const std::string& path);

/// A ground-truth grid CSV (same layout as the occupancy CSV, real values).
GroundTruth load_truth_grid_csv(const std::string& path, const LakeMap& map);

std::string read_file(const std::string& path);

}  // namespace aquafel::io
