#include "aquafel/core/capacity.hpp"

#include <cmath>
#include <sstream>

namespace aquafel {

double expected_samples(const MissionConfig& mission) {
  const double spacing = mission.lambda * mission.gp.length_scale;
  if (!(spacing > 0) || !(mission.total_distance >= 0)) return HUGE_VAL;
  return mission.vehicles * (mission.total_distance / spacing + 1.0);
}

std::string dense_gp_capacity_problem(int water_cells, const MissionConfig& mission) {
  if (mission.gp.backend != GpBackend::kDense) return "";
  const char* sparse =
      "or the sparse backend `gmrf`: model: {backend: gmrf} in the scenario, --set backend=gmrf "
      "in aquafel-experiment";
  const double n = expected_samples(mission);
  std::ostringstream o;
  if (water_cells > kDenseGpMaxWaterCells) {
    o << "the lake has " << water_cells << " water cells: the dense GP backend handles at most "
      << kDenseGpMaxWaterCells << " water cells in reasonable time and memory (use a coarser "
      << "cell size; " << sparse << ")";
  } else if (n > kDenseGpMaxSamples || n * water_cells > kDenseGpMaxSampleCells) {
    o << "the mission would take about " << std::round(n) << " samples (" << mission.vehicles
      << " vehicles, " << std::round(mission.total_distance) << " cells each) on " << water_cells
      << " water cells: the dense GP backend handles at most " << kDenseGpMaxSamples
      << " samples and " << static_cast<long long>(kDenseGpMaxSampleCells)
      << " samples x water cells in reasonable time and memory (shorten the distances or use a "
      << "coarser cell size; " << sparse << ")";
  }
  return o.str();
}

}  // namespace aquafel
