/// Time per sampling event of the learners' models on a synthetic elliptic lake.
///   aquafel_gp_bench --cells N --samples n [--backend gmrf|dense] [--events K]
///                    [--fit-evals E] [--updown 0|1] [--alpha A] [--mesh-spacing H]
///                    [--max-nodes M] [--vehicles V --refresh-events R]
/// --fit-evals caps the GMRF's ML-II evaluations (large lakes: time per evaluation x the usual
/// count); --updown 0 skips the refactor-vs-updown comparison (its simplicial factor is slow).
/// Adds n-1 samples at random water cells (smooth field), then K sampling events of one new
/// sample each, timing fit (ML-II), posterior mean and std separately (median over events).
/// GMRF also: the cost of one new sample at fixed hyper-parameters by numeric refactorisation
/// vs rank-one update (cholmod_updown). Peak memory: run under /usr/bin/time -v.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "aquafel/core/gmrf.hpp"
#include "aquafel/core/learner.hpp"

using namespace aquafel;

namespace {
double now_s() {
  using C = std::chrono::steady_clock;
  return std::chrono::duration<double>(C::now().time_since_epoch()).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
/// An ellipse with semi-axes 1.5 b and b holding about `cells` water cells.
LakeMap lake(int cells) {
  const double b = std::sqrt(cells / (1.5 * 3.14159265358979));
  const int w = int(std::ceil(3.0 * b)) + 2, h = int(std::ceil(2.0 * b)) + 2;
  std::vector<std::uint8_t> occ(std::size_t(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = (x + 0.5 - w / 2.0) / (1.5 * b), v = (y + 0.5 - h / 2.0) / b;
      occ[std::size_t(y) * w + x] = u * u + v * v <= 1.0;
    }
  return LakeMap(w, h, std::move(occ), 100.0, "ellipse");
}
double field(Cell c) { return 0.5 + 0.3 * std::sin(0.05 * c.x) * std::cos(0.04 * c.y); }
}  // namespace

int main(int argc, char** argv) {
  int cells = 6000, samples = 100, events = 3, fit_evals = 0, updown = 1;
  int alpha = 2, mesh_spacing = 0, max_nodes = 1 << 30, vehicles = 0, refresh_events = 0;
  std::string backend = "gmrf";
  const std::map<std::string, int*> flags{
      {"--cells", &cells},   {"--samples", &samples},         {"--events", &events},
      {"--fit-evals", &fit_evals}, {"--updown", &updown},      {"--alpha", &alpha},
      {"--mesh-spacing", &mesh_spacing}, {"--max-nodes", &max_nodes}, {"--vehicles", &vehicles},
      {"--refresh-events", &refresh_events}};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const auto f = flags.find(k);
    if (f != flags.end()) {
      *f->second = std::atoi(argv[i + 1]);
    } else if (k == "--backend") {
      backend = argv[i + 1];
    } else {
      std::fprintf(stderr, "usage: %s --cells N --samples n [--backend gmrf|dense] [--events K]\n",
                   argv[0]);
      return 2;
    }
  }
  const LakeMap map = lake(cells);
  const int n = map.num_water();
  std::mt19937_64 rng(1);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  auto sample = [&](int k) {
    Sample s;
    s.position = centre_of(map.water_cells()[order[k % n]]);
    s.value = field(map.water_cells()[order[k % n]]);
    return s;
  };
  std::vector<double> tf, tm, ts, evals;
  double ls = 0;
  if (backend == "dense") {
    GpConfig gp;
    Learner learner(map, gp);
    for (int k = 0; k < samples - 1; ++k) learner.add(sample(k));
    std::vector<double> mean, sd;
    for (int e = 0; e < events; ++e) {
      const int before = learner.num_evaluations();
      double t0 = now_s();
      ls = learner.add_and_fit(sample(samples - 1 + e));
      tf.push_back(now_s() - t0);
      evals.push_back(learner.num_evaluations() - before);
      t0 = now_s();
      mean = learner.mean_on_lake();
      tm.push_back(now_s() - t0);
      t0 = now_s();
      learner.predict_lake(mean, sd);  // mean and std together (cached V)
      ts.push_back(now_s() - t0);
    }
    std::printf(
        "dense cells %d samples %d | fit %.4f s (%.0f evals) | mean %.4f s | mean+std %.4f s | l "
        "%.2f\n",
        n, samples, median(tf), median(evals), median(tm), median(ts), ls);
    return 0;
  }
  GmrfConfig c;  // the Learner's mapping of the default GpConfig: range = 2 l in [0.2, 20]
  if (fit_evals > 0) c.max_evaluations = fit_evals, c.grid_points = std::max(2, fit_evals - 2);
  c.alpha = alpha;
  c.mesh_spacing = mesh_spacing;
  c.max_nodes = max_nodes;
  double t0 = now_s();
  Gmrf g(map, c);
  const double t_analyse = now_s() - t0;
  for (int k = 0; k < samples - 1; ++k) {
    const Sample s = sample(k);
    g.add(map.water_index(s.cell()), s.value);
  }
  std::vector<double> mean(n), sd(n);
  for (int e = 0; e < events; ++e) {
    const Sample s = sample(samples - 1 + e);
    g.add(map.water_index(s.cell()), s.value);
    t0 = now_s();
    const GmrfFit f = g.fit();
    tf.push_back(now_s() - t0);
    evals.push_back(f.evaluations);
    g.add(map.water_index(s.cell()), s.value);  // same value: drops the cached mean only
    t0 = now_s();
    g.mean(mean.data());  // forward and back substitution with the kept factor
    tm.push_back(now_s() - t0);
    t0 = now_s();
    g.stddev(sd.data());
    ts.push_back(now_s() - t0);
  }
  const long nnz = g.factor_nonzeros();
  std::printf(
      "gmrf cells %d samples %d alpha %d | mesh h %d, %d nodes | analyse %.3f s | fit %.3f s "
      "(%.0f evals, %.3f s each) | mean %.4f s | std %.3f s | nnz(L) %.3g | range %.2f var %.3f\n",
      n, samples, alpha, g.mesh_spacing(), g.num_nodes(), t_analyse, median(tf), median(evals),
      median(tf) / std::max(1.0, median(evals)), median(tm), median(ts), double(nnz), g.range(),
      g.variance());
  std::fflush(stdout);
  if (refresh_events > 0) {
    // Sampling events between scheduled fits: V new samples each, then the numeric
    // refactorisation and the mean (one solve), then the std (selected inversion).
    std::vector<double> tr, tsd, tot;
    int next = samples + events;
    for (int e = 0; e < refresh_events; ++e) {
      for (int v = 0; v < std::max(1, vehicles); ++v) {
        const Sample s = sample(next++);
        g.add(map.water_index(s.cell()), s.value);
      }
      t0 = now_s();
      g.mean(mean.data());
      tr.push_back(now_s() - t0);
      t0 = now_s();
      g.stddev(sd.data());
      tsd.push_back(now_s() - t0);
      tot.push_back(tr.back() + tsd.back());
    }
    std::printf(
        "  refresh per event (%d new samples, no fit; %d events): refactor+mean %.3f s, std %.3f "
        "s, total median %.3f s max %.3f s\n",
        std::max(1, vehicles), refresh_events, median(tr), median(tsd), median(tot),
        *std::max_element(tot.begin(), tot.end()));
    std::fflush(stdout);
  }
  if (!updown) return 0;
  // One new sample at fixed hyper-parameters: refactor vs updown (both then solve the mean).
  std::vector<double> tr, tu;
  GmrfConfig cu = c;
  cu.optimise = false;
  cu.range = g.range();
  cu.update = GmrfUpdate::kUpdown;
  Gmrf u(map, cu);
  for (int k = 0; k < samples; ++k) {
    const Sample s = sample(k);
    u.add(map.water_index(s.cell()), s.value);
  }
  t0 = now_s();
  u.mean(mean.data());  // first (simplicial LDL^T) factorisation
  const double t_simplicial = now_s() - t0;
  GmrfConfig cr = cu;
  cr.update = GmrfUpdate::kRefactor;
  Gmrf r(map, cr);
  for (int k = 0; k < samples; ++k) {
    const Sample s = sample(k);
    r.add(map.water_index(s.cell()), s.value);
  }
  r.mean(mean.data());
  for (int e = 0; e < events; ++e) {
    const Sample s = sample(samples + events + e);
    t0 = now_s();
    r.add(map.water_index(s.cell()), s.value);
    r.mean(mean.data());
    tr.push_back(now_s() - t0);
    t0 = now_s();
    u.add(map.water_index(s.cell()), s.value);
    u.mean(mean.data());
    tu.push_back(now_s() - t0);
  }
  std::printf(
      "  new sample at fixed hyper-parameters: refactor+solve %.4f s, updown+solve %.4f s "
      "(simplicial LDL^T first factorisation %.3f s)\n",
      median(tr), median(tu), t_simplicial);
  return 0;
}
