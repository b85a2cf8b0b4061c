/// Dense GP and GMRF on the same samples, cell by cell (issue 11, accuracy on the paper grid).
///   aquafel_gp_accuracy MAP.csv TRUTHS.jsonl [--vehicles V] [--samples-per-vehicle S]
///                       [--spacing D] [--range-max R] [--alpha A] [--seed K] [--extension E]
///                       [--lattice D] [--noise N] [--max-nodes M] [--neumann 0/1]
/// For every ground truth of V vehicles: V random bouncing tracks (1 cell per step, a sample
/// every D cells, S samples each), then the dense GP (GpConfig defaults, ML-II) and the GMRF
/// (the Learner's mapping, or the overrides) are fitted on exactly those samples (--lattice D:
/// instead, every D-th water cell at least 2 cells off the shore, where vehicles may sail). Prints the
/// lake MSE and the maximum absolute error of each, and their ratio.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "aquafel/core/learner.hpp"
#include "aquafel/core/truth.hpp"
#include "aquafel/io/formats.hpp"

using namespace aquafel;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MAP.csv TRUTHS.jsonl [options]\n", argv[0]);
    return 2;
  }
  int vehicles = 4, per_vehicle = 50, lattice = 0;
  double spacing = 3.75;
  std::uint64_t seed = 1;
  GpConfig gm;
  gm.backend = GpBackend::kGmrf;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const double v = std::atof(argv[i + 1]);
    if (k == "--vehicles") vehicles = int(v);
    else if (k == "--samples-per-vehicle") per_vehicle = int(v);
    else if (k == "--spacing") spacing = v;
    else if (k == "--seed") seed = std::uint64_t(v);
    else if (k == "--range-max") gm.gmrf_range_max = v;
    else if (k == "--alpha") gm.gmrf_alpha = int(v);
    else if (k == "--mesh-spacing") gm.gmrf_mesh_spacing = int(v);
    else if (k == "--extension") gm.gmrf_extension = int(v);
    else if (k == "--neumann") gm.gmrf_edge = v == 0 ? GmrfEdge::kAbsorbing : GmrfEdge::kNeumann;
    else if (k == "--lattice") lattice = int(v);
    else if (k == "--noise") gm.noise = v;
    else if (k == "--max-nodes") gm.gmrf_max_nodes = int(v);
    else if (k == "--length-scale-max") gm.length_scale_max = v, gm.length_scale = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const LakeMap map = io::load_map(argv[1]);
  const auto truths = io::load_truths_jsonl(argv[2]);
  const int n = map.num_water();
  double sum_ratio = 0, sum_d = 0, sum_g = 0, sum_md = 0, sum_mg = 0, sum_pd = 0, sum_pg = 0;
  int runs = 0;
  for (const auto& t : truths) {
    if (t.vehicles != vehicles) continue;
    const GroundTruth truth = shekel_truth(map, t.peaks);
    const std::vector<double> tw = truth.on_water(map);
    std::mt19937_64 rng(seed + t.seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Sample> samples;
    if (lattice > 0) {  // every D-th cell off the shore band
      for (const Cell c : map.water_cells()) {
        if (c.x % lattice || c.y % lattice) continue;
        bool off_shore = true;
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) off_shore = off_shore && map.is_water(Cell{c.x + dx, c.y + dy});
        if (!off_shore) continue;
        Sample s;
        s.position = centre_of(c);
        s.value = truth.sample(s.position);
        samples.push_back(s);
      }
    }
    for (int v = 0; v < vehicles && lattice <= 0; ++v) {
      Vec2 p = centre_of(map.water_cells()[std::size_t(u(rng) * n) % n]);
      double h = 2 * M_PI * u(rng), travelled = 0;
      while (int(samples.size()) < (v + 1) * per_vehicle) {
        Vec2 q{p.x + std::cos(h), p.y + std::sin(h)};
        if (!map.is_water(q)) {
          h = 2 * M_PI * u(rng);
          continue;
        }
        p = q;
        travelled += 1;
        if (travelled >= spacing) {
          travelled = 0;
          Sample s;
          s.vehicle = v;
          s.position = p;
          s.value = truth.sample(p);
          samples.push_back(s);
        }
      }
    }
    // Distance of every water cell to its nearest sample (cells), for the error profile.
    std::vector<double> dnear(n, 1e9);
    for (int i = 0; i < n; ++i)
      for (const Sample& q : samples)
        dnear[i] = std::min(dnear[i], distance(centre_of(map.water_cells()[i]), q.position));
    const double edges[] = {0.75, 3, 6, 12, 1e9};
    // The truth's highest water within 10 cells of each of its peaks: the peak error is the mean
    // |error| there (the planners' "Error (Peaks)" is that at the truth's action-zone centres).
    std::vector<int> peak_cells;
    for (const ShekelPeak& pk : t.peaks) {
      int w = -1;
      for (int i = 0; i < n; ++i)
        if (distance(centre_of(map.water_cells()[i]), Vec2{pk.x, pk.y}) <= 10 && (w < 0 || tw[i] > tw[w])) w = i;
      if (w >= 0) peak_cells.push_back(w);
    }
    double mse[2], peak[2], peak_err[2];
    GpConfig dense;
    for (int b = 0; b < 2; ++b) {
      Learner l(map, b == 0 ? dense : gm);
      for (std::size_t k = 0; k + 1 < samples.size(); ++k) l.add(samples[k]);
      l.add_and_fit(samples.back());
      std::vector<double> mean, sd;
      l.predict_lake(mean, sd);
      double s = 0, m = 0, bin[5] = {0, 0, 0, 0, 0};
      int cnt[5] = {0, 0, 0, 0, 0};
      for (int i = 0; i < n; ++i) {
        const double e = mean[i] - tw[i];
        s += e * e;
        m = std::max(m, std::abs(e));
        int k = 0;
        while (dnear[i] > edges[k]) ++k;
        bin[k] += e * e, ++cnt[k];
      }
      std::printf("   mse by distance to the nearest sample (<0.75, <3, <6, <12, more):");
      for (int k = 0; k < 5; ++k) std::printf(" %.6f (%d)", cnt[k] ? bin[k] / cnt[k] : 0.0, cnt[k]);
      std::printf("\n");
      double pe = 0;
      std::string signed_errors;  // model - truth at each peak cell
      for (int w : peak_cells) {
        pe += std::abs(mean[w] - tw[w]);
        char buf[32];
        std::snprintf(buf, sizeof buf, " %+.5f", mean[w] - tw[w]);
        signed_errors += buf;
      }
      peak_err[b] = peak_cells.empty() ? 0.0 : pe / double(peak_cells.size());
      mse[b] = s / n, peak[b] = m;
      std::printf("%s seed %llu | ls %.2f | mse %.6f | max err %.4f | peak err %.5f (model - truth:%s)\n",
                  b ? "gmrf " : "dense", (unsigned long long)t.seed, l.length_scale(), mse[b],
                  peak[b], peak_err[b], signed_errors.c_str());
    }
    sum_d += mse[0], sum_g += mse[1], sum_md += peak[0], sum_mg += peak[1];
    sum_pd += peak_err[0], sum_pg += peak_err[1];
    sum_ratio += mse[1] / mse[0];
    ++runs;
  }
  std::printf("mean over %d truths: mse dense %.6f gmrf %.6f (ratio of means %.2f, mean ratio %.2f)"
              " | max err dense %.4f gmrf %.4f | peak err dense %.5f gmrf %.5f\n",
              runs, sum_d / runs, sum_g / runs, sum_g / sum_d, sum_ratio / runs, sum_md / runs,
              sum_mg / runs, sum_pd / runs, sum_pg / runs);
  return 0;
}
