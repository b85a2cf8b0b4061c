#pragma once
/// What the dense Gaussian process (gp.hpp) can do in reasonable time and memory. One place for
/// the limits, so every entry point (scenario loader, experiment tool) refuses the same missions
/// early with the same message instead of running for many minutes or exhausting memory.
///
/// Cost of one sampling event with n samples on m water cells: the ML-II fit is O(n^3) per
/// likelihood evaluation (up to 40) and, when the length-scale changed, the whole-lake predict
/// recomputes V = L^-1 K*^T in O(n^2 m); V holds capacity(n) x m doubles. Measured on the 2-core
/// development machine (Release, one core), 200 samples, a rough field that moves the
/// length-scale at every fit (worst case): 0.08 / 0.19 / 0.50 / 0.83 / 2.6 s for the slowest
/// event on 6k / 20k / 50k / 100k / 200k water cells (0.45 GB resident at 100k, 0.9 GB at 200k).
/// On 9k cells: 480 samples 41 s in all, 960 samples 634 s (worst case); whole simulated
/// missions on smooth Shekel fields 0.4 s (410 samples), 1.4 s (790), 16 s (1920).
#include <string>

#include "aquafel/core/mission.hpp"

namespace aquafel {

/// Most water cells the dense backend is run on (a whole-lake predict stays below ~1 s).
constexpr int kDenseGpMaxWaterCells = 100000;
/// Most samples a mission may be expected to take with the dense backend.
constexpr double kDenseGpMaxSamples = 2000.0;
/// Most samples x water cells (memory of the predict cache, ~8 bytes each, up to twice that).
constexpr double kDenseGpMaxSampleCells = 4e7;

/// Samples the fleet is expected to take: every vehicle samples each lambda * length-scale of
/// travel (cells), with the initial length-scale; a smaller fitted one makes it more.
double expected_samples(const MissionConfig& mission);

/// Why the dense GP cannot run `mission` on a lake of `water_cells` water cells in reasonable
/// time and memory, or "" when it can. The message names the limit and the alternative.
std::string dense_gp_capacity_problem(int water_cells, const MissionConfig& mission);

}  // namespace aquafel
