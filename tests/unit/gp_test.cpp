#include "aquafel/core/gp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "aquafel/core/learner.hpp"
#include "aquafel/core/truth.hpp"
#include "test_maps.hpp"

namespace aquafel {
namespace {

constexpr double kPi = 3.14159265358979323846;

double rbf(Cell a, Cell b, double s2, double ls) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return s2 * std::exp(-(dx * dx + dy * dy) / (2.0 * ls * ls));
}

GpConfig fixed_config(double ls, double s2 = 1.0, double noise = 1e-6) {
  GpConfig c;
  c.length_scale = ls;
  c.length_scale_min = 0.1;
  c.length_scale_max = std::max(10.0, ls);
  c.signal_variance = s2;
  c.noise = noise;
  c.optimise = false;
  return c;
}

GpConfig fitting_config(double start, double lo, double hi) {
  GpConfig c;
  c.length_scale = start;
  c.length_scale_min = lo;
  c.length_scale_max = hi;
  c.optimise = true;
  return c;
}

/// Dense reference posterior with a general (LU) solve, independent of the Cholesky code.
struct Posterior {
  double mean = 0.0, sd = 0.0;
};
Posterior dense_posterior(const std::vector<Cell>& x, const std::vector<double>& y, Cell q,
                          double ls, double s2, double noise) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd k(n, n);
  Eigen::VectorXd ks(n), yv(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) k(i, j) = rbf(x[i], x[j], s2, ls) + (i == j ? noise : 0.0);
    ks[i] = rbf(x[i], q, s2, ls);
    yv[i] = y[i];
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(k);
  Posterior p;
  p.mean = ks.dot(lu.solve(yv));
  p.sd = std::sqrt(std::max(0.0, s2 - ks.dot(lu.solve(ks))));
  return p;
}

double dense_lml(const std::vector<Cell>& x, const std::vector<double>& y, double ls, double s2,
                 double noise) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd k(n, n);
  Eigen::VectorXd yv(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) k(i, j) = rbf(x[i], x[j], s2, ls) + (i == j ? noise : 0.0);
    yv[i] = y[i];
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(k);
  return -0.5 * yv.dot(lu.solve(yv)) - 0.5 * std::log(lu.determinant()) -
         0.5 * n * std::log(2.0 * kPi);
}

/// Portable uniform in [0, 1) from the raw engine output (distributions are not portable).
double unit(std::mt19937_64& rng) { return double(rng() >> 11) * (1.0 / 9007199254740992.0); }

/// A smooth field (three bumps of width ~3 cells) sampled at `n` distinct cells of a 30x30 box.
void smooth_data(int n, std::uint64_t seed, std::vector<Cell>* x, std::vector<double>* y) {
  std::mt19937_64 rng(seed);
  x->clear();
  y->clear();
  while (static_cast<int>(x->size()) < n) {
    const Cell c{int(unit(rng) * 30), int(unit(rng) * 30)};
    if (std::find(x->begin(), x->end(), c) != x->end()) continue;
    auto b = [&](double cx, double cy, double h) {
      const double dx = c.x - cx, dy = c.y - cy;
      return h * std::exp(-(dx * dx + dy * dy) / (2.0 * 9.0));
    };
    x->push_back(c);
    y->push_back(b(8, 9, 1.0) + b(21, 18, 0.7) - b(12, 24, 0.5));
  }
}

void predict_one(const GaussianProcess& gp, Cell q, double* mean, double* sd) {
  GpQuery query({q});
  gp.predict(query, mean, sd);
}

TEST(GaussianProcess, NoDataPredictionIsThePrior) {
  GaussianProcess gp(fixed_config(3.0, 2.5));
  GpQuery q({{0, 0}, {5, 7}, {100, 3}});
  std::vector<double> mean(3, 9.0), sd(3, 9.0), mo(3, 9.0);
  gp.predict(q, mean.data(), sd.data());
  gp.predict_mean(q.cells(), mo.data());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(mean[i], 0.0);
    EXPECT_DOUBLE_EQ(sd[i], std::sqrt(2.5));
    EXPECT_EQ(mo[i], 0.0);
  }
  EXPECT_EQ(gp.fit().status, FitStatus::kNoData);
  double lml = 0.0, g = 0.0;
  EXPECT_FALSE(gp.log_likelihood(3.0, &lml, &g));
}

TEST(GaussianProcess, OnePointPosteriorMatchesClosedForm) {
  const double s2 = 1.7, ls = 2.5, noise = 1e-4;
  GaussianProcess gp(fixed_config(ls, s2, noise));
  ASSERT_TRUE(gp.add({3, 4}, 0.8));
  const Cell q{5, 3};  // d^2 = 5
  const double ks = s2 * std::exp(-5.0 / (2.0 * ls * ls));
  const double mean_cf = ks * 0.8 / (s2 + noise);
  const double sd_cf = std::sqrt(s2 - ks * ks / (s2 + noise));
  double mean = 0, sd = 0;
  predict_one(gp, q, &mean, &sd);
  EXPECT_NEAR(mean, mean_cf, 1e-12);
  EXPECT_NEAR(sd, sd_cf, 1e-12);
  // At the sample itself: mean ~ y s2/(s2+noise), variance s2 noise/(s2+noise).
  predict_one(gp, {3, 4}, &mean, &sd);
  EXPECT_NEAR(mean, 0.8 * s2 / (s2 + noise), 1e-12);
  EXPECT_NEAR(sd, std::sqrt(s2 * noise / (s2 + noise)), 1e-9);
}

TEST(GaussianProcess, TwoPointPosteriorMatchesClosedForm) {
  const double s2 = 1.0, ls = 3.0, noise = 1e-3;
  GaussianProcess gp(fixed_config(ls, s2, noise));
  const Cell a{0, 0}, b{4, 0};
  const double ya = 1.0, yb = -0.5;
  gp.add(a, ya);
  gp.add(b, yb);
  const Cell q{2, 1};
  // K + noise I = [[p, r], [r, p]], inverse = [[p, -r], [-r, p]] / (p^2 - r^2).
  const double p = s2 + noise, r = s2 * std::exp(-16.0 / (2.0 * ls * ls));
  const double det = p * p - r * r;
  const double ka = s2 * std::exp(-5.0 / (2.0 * ls * ls)), kb = ka;  // both at d^2 = 5
  const double wa = (p * ka - r * kb) / det, wb = (-r * ka + p * kb) / det;  // (K+nI)^-1 k*
  const double mean_cf = wa * ya + wb * yb;
  const double sd_cf = std::sqrt(s2 - (ka * wa + kb * wb));
  double mean = 0, sd = 0;
  predict_one(gp, q, &mean, &sd);
  EXPECT_NEAR(mean, mean_cf, 1e-12);
  EXPECT_NEAR(sd, sd_cf, 1e-12);
  // An asymmetric query cell.
  const Cell q2{5, 2};
  const double ka2 = s2 * std::exp(-29.0 / (2.0 * ls * ls)), kb2 = s2 * std::exp(-5.0 / (2.0 * ls * ls));
  const double wa2 = (p * ka2 - r * kb2) / det, wb2 = (-r * ka2 + p * kb2) / det;
  predict_one(gp, q2, &mean, &sd);
  EXPECT_NEAR(mean, wa2 * ya + wb2 * yb, 1e-12);
  EXPECT_NEAR(sd, std::sqrt(s2 - (ka2 * wa2 + kb2 * wb2)), 1e-12);
}

TEST(GaussianProcess, ThreePointPosteriorMatchesDenseSolve) {
  const double s2 = 0.8, ls = 2.0, noise = 1e-6;
  GaussianProcess gp(fixed_config(ls, s2, noise));
  const std::vector<Cell> x{{1, 1}, {4, 2}, {2, 5}};
  const std::vector<double> y{0.3, 1.2, -0.4};
  for (int i = 0; i < 3; ++i) gp.add(x[i], y[i]);
  const std::vector<Cell> qs{{0, 0}, {3, 3}, {4, 2}, {30, 30}, {2, 4}};
  GpQuery q(qs);
  std::vector<double> mean(qs.size()), sd(qs.size()), mo(qs.size());
  gp.predict(q, mean.data(), sd.data());
  gp.predict_mean(qs, mo.data());
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const Posterior ref = dense_posterior(x, y, qs[i], ls, s2, noise);
    EXPECT_NEAR(mean[i], ref.mean, 1e-9) << "cell " << i;
    EXPECT_NEAR(sd[i], ref.sd, 1e-9) << "cell " << i;
    EXPECT_NEAR(mo[i], mean[i], 1e-12) << "cell " << i;
  }
  // Far from the data the posterior is the prior.
  EXPECT_NEAR(mean[3], 0.0, 1e-12);
  EXPECT_NEAR(sd[3], std::sqrt(s2), 1e-12);
}

TEST(GaussianProcess, TwoPointLogMarginalLikelihoodMatchesClosedForm) {
  const double s2 = 1.3, noise = 1e-2;
  GaussianProcess gp(fixed_config(2.0, s2, noise));
  const double ya = 0.9, yb = 0.2;
  gp.add({1, 2}, ya);
  gp.add({3, 5}, yb);  // d^2 = 13
  for (double ls : {0.8, 2.0, 5.0}) {
    const double p = s2 + noise, r = s2 * std::exp(-13.0 / (2.0 * ls * ls));
    const double det = p * p - r * r;
    const double quad = (p * ya * ya - 2.0 * r * ya * yb + p * yb * yb) / det;
    const double lml_cf = -0.5 * quad - 0.5 * std::log(det) - std::log(2.0 * kPi);
    double lml = 0.0, g = 0.0;
    ASSERT_TRUE(gp.log_likelihood(ls, &lml, &g));
    EXPECT_NEAR(lml, lml_cf, 1e-12) << "ls " << ls;
    // Analytic d/dlog l of the closed form: dr/dlog l = r d^2 / l^2, only K's off-diagonal moves.
    const double dr = r * 13.0 / (ls * ls);
    const double dquad = (-2.0 * ya * yb * dr) / det + quad * (2.0 * r * dr) / det;
    const double dlogdet = -2.0 * r * dr / det;
    EXPECT_NEAR(g, -0.5 * dquad - 0.5 * dlogdet, 1e-10) << "ls " << ls;
  }
}

TEST(GaussianProcess, LogLikelihoodGradientMatchesCentralDifferences) {
  std::vector<Cell> x;
  std::vector<double> y;
  smooth_data(15, 7, &x, &y);
  GaussianProcess gp(fixed_config(3.0, 1.0, 1e-4));
  for (std::size_t i = 0; i < x.size(); ++i) gp.add(x[i], y[i]);
  const double h = 1e-4;
  for (double ls : {0.6, 1.3, 2.7, 4.0, 7.5}) {
    double lml = 0, g = 0, lp = 0, lm = 0;
    ASSERT_TRUE(gp.log_likelihood(ls, &lml, &g));
    ASSERT_TRUE(gp.log_likelihood(ls * std::exp(h), &lp, nullptr));
    ASSERT_TRUE(gp.log_likelihood(ls * std::exp(-h), &lm, nullptr));
    const double fd = (lp - lm) / (2.0 * h);
    EXPECT_NEAR(g, fd, 1e-5 * std::max(1.0, std::abs(fd))) << "ls " << ls;
    EXPECT_NEAR(lml, dense_lml(x, y, ls, 1.0, 1e-4), 1e-7 * std::max(1.0, std::abs(lml)))
        << "ls " << ls;
  }
}

/// Checks the ML-II optimality conditions of a fit and returns the gradient at the optimum.
double check_fit_optimality(const GaussianProcess& gp, const FitSummary& s) {
  const GpConfig& c = gp.config();
  EXPECT_GE(s.length_scale, c.length_scale_min);
  EXPECT_LE(s.length_scale, c.length_scale_max);
  EXPECT_DOUBLE_EQ(gp.length_scale(), s.length_scale);
  double lml = 0, g = 0;
  EXPECT_TRUE(gp.log_likelihood(s.length_scale, &lml, &g));
  EXPECT_NEAR(s.log_marginal_likelihood, lml, 1e-8 * std::max(1.0, std::abs(lml)));
  switch (s.status) {
    case FitStatus::kConverged: {
      EXPECT_LT(std::abs(g), 1e-4) << "interior optimum must be stationary";
      double up = 0, down = 0;
      gp.log_likelihood(s.length_scale * 1.02, &up, nullptr);
      gp.log_likelihood(s.length_scale / 1.02, &down, nullptr);
      EXPECT_GE(lml, up);
      EXPECT_GE(lml, down);
      break;
    }
    case FitStatus::kAtUpperBound:
      EXPECT_DOUBLE_EQ(s.length_scale, c.length_scale_max);
      EXPECT_GT(g, 0.0) << "at the upper bound the likelihood must still rise outward";
      break;
    case FitStatus::kAtLowerBound:
      EXPECT_DOUBLE_EQ(s.length_scale, c.length_scale_min);
      EXPECT_LT(g, 0.0) << "at the lower bound the likelihood must still rise outward";
      break;
    default:
      ADD_FAILURE() << "unexpected fit status " << int(s.status);
  }
  return g;
}

TEST(GaussianProcess, MlFitOfSmoothFieldIsInteriorAndStationary) {
  std::vector<Cell> x;
  std::vector<double> y;
  smooth_data(40, 3, &x, &y);
  GaussianProcess gp(fitting_config(1.0, 0.1, 40.0));
  for (std::size_t i = 0; i < x.size(); ++i) gp.add(x[i], y[i]);
  const FitSummary s = gp.fit();
  EXPECT_EQ(s.status, FitStatus::kConverged);
  EXPECT_GT(s.evaluations, 0);
  check_fit_optimality(gp, s);
  // The bumps have width 3 cells: the fitted length-scale is of that order.
  EXPECT_GT(s.length_scale, 1.5);
  EXPECT_LT(s.length_scale, 6.0);
}

TEST(GaussianProcess, MlFitStopsAtUpperBoundWithGradientPointingOutward) {
  std::vector<Cell> x;
  std::vector<double> y;
  smooth_data(40, 3, &x, &y);
  GaussianProcess gp(fitting_config(0.5, 0.2, 1.2));
  for (std::size_t i = 0; i < x.size(); ++i) gp.add(x[i], y[i]);
  const FitSummary s = gp.fit();
  EXPECT_EQ(s.status, FitStatus::kAtUpperBound);
  check_fit_optimality(gp, s);
}

TEST(GaussianProcess, MlFitStopsAtLowerBoundForRoughData) {
  // Neighbouring cells of opposite sign: white noise, the likelihood wants l -> 0.
  GaussianProcess gp(fitting_config(4.0, 1.5, 10.0));
  for (int yy = 0; yy < 6; ++yy)
    for (int xx = 0; xx < 6; ++xx) gp.add({xx, yy}, ((xx + yy) % 2 ? 1.0 : -1.0));
  const FitSummary s = gp.fit();
  EXPECT_EQ(s.status, FitStatus::kAtLowerBound);
  check_fit_optimality(gp, s);
}

TEST(GaussianProcess, FixedLengthScaleFitKeepsIt) {
  std::vector<Cell> x;
  std::vector<double> y;
  smooth_data(10, 5, &x, &y);
  GaussianProcess gp(fixed_config(2.2));
  for (std::size_t i = 0; i < x.size(); ++i) gp.add(x[i], y[i]);
  const FitSummary s = gp.fit();
  EXPECT_EQ(s.status, FitStatus::kFixed);
  EXPECT_EQ(s.length_scale, 2.2);
  EXPECT_EQ(gp.length_scale(), 2.2);
  EXPECT_NEAR(s.log_marginal_likelihood, dense_lml(x, y, 2.2, 1.0, 1e-6), 1e-6);
}

TEST(GaussianProcess, FittedPosteriorMatchesDenseSolveAtFittedLengthScale) {
  std::vector<Cell> x;
  std::vector<double> y;
  smooth_data(25, 11, &x, &y);
  GaussianProcess gp(fitting_config(1.0, 0.1, 40.0));
  for (std::size_t i = 0; i < x.size(); ++i) gp.add(x[i], y[i]);
  const FitSummary s = gp.fit();
  ASSERT_NE(s.length_scale, 1.0);  // the fitted factor, not the anchor, is used below
  const std::vector<Cell> qs{{0, 0}, {8, 9}, {15, 15}, {29, 29}, x[3]};
  GpQuery q(qs);
  std::vector<double> mean(qs.size()), sd(qs.size());
  gp.predict(q, mean.data(), sd.data());
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const Posterior ref = dense_posterior(x, y, qs[i], s.length_scale, 1.0, 1e-6);
    EXPECT_NEAR(mean[i], ref.mean, 1e-6) << "cell " << i;
    EXPECT_NEAR(sd[i], ref.sd, 1e-6) << "cell " << i;
  }
}

TEST(GaussianProcess, IncrementalFitsEqualOneBatchFit) {
  std::vector<Cell> x;
  std::vector<double> y;
  smooth_data(30, 21, &x, &y);
  const GpConfig cfg = fitting_config(2.0, 0.3, 30.0);
  GaussianProcess inc(cfg);
  std::vector<Cell> grid;
  for (int yy = 0; yy < 30; yy += 3)
    for (int xx = 0; xx < 30; xx += 3) grid.push_back({xx, yy});
  const int m = static_cast<int>(grid.size());
  GpQuery reused(grid);
  std::vector<double> mr(m), sr(m), mf(m), sf(m);
  for (std::size_t i = 0; i < x.size(); ++i) {
    inc.add(x[i], y[i]);
    if (i % 3 != 2) inc.fit();  // some adds are predicted before the next fit (stale factor)
    // Cache-reuse path vs a fresh query after every add.
    inc.predict(reused, mr.data(), sr.data());
    GpQuery fresh(grid);
    inc.predict(fresh, mf.data(), sf.data());
    for (int c = 0; c < m; ++c) {
      ASSERT_NEAR(mr[c], mf[c], 1e-9) << "after sample " << i << " cell " << c;
      ASSERT_NEAR(sr[c], sf[c], 1e-9) << "after sample " << i << " cell " << c;
    }
  }
  const FitSummary si = inc.fit();
  GaussianProcess batch(cfg);
  for (std::size_t i = 0; i < x.size(); ++i) batch.add(x[i], y[i]);
  const FitSummary sb = batch.fit();
  EXPECT_NEAR(si.length_scale, sb.length_scale, 1e-9);
  EXPECT_NEAR(si.log_marginal_likelihood, sb.log_marginal_likelihood, 1e-9);
  inc.predict(reused, mr.data(), sr.data());
  GpQuery bq(grid);
  batch.predict(bq, mf.data(), sf.data());
  for (int c = 0; c < m; ++c) {
    EXPECT_NEAR(mr[c], mf[c], 1e-9) << "cell " << c;
    EXPECT_NEAR(sr[c], sf[c], 1e-9) << "cell " << c;
  }
}

TEST(GaussianProcess, RepeatedPredictOnOneQueryEqualsFreshQueriesWithFixedLengthScale) {
  // Anchor-only path: the factor and the query cache grow row by row.
  std::vector<Cell> x;
  std::vector<double> y;
  smooth_data(30, 4, &x, &y);
  GaussianProcess gp(fixed_config(2.5));
  std::vector<Cell> grid;
  for (int yy = 0; yy < 30; yy += 2)
    for (int xx = 0; xx < 30; xx += 2) grid.push_back({xx, yy});
  const int m = static_cast<int>(grid.size());
  GpQuery reused(grid);
  std::vector<double> mr(m), sr(m), mf(m), sf(m);
  for (std::size_t i = 0; i < x.size(); ++i) {
    gp.add(x[i], y[i]);
    gp.predict(reused, mr.data(), sr.data());
    if (i % 2) gp.predict(reused, mr.data(), sr.data());  // twice without change: pure reuse
    GpQuery fresh(grid);
    gp.predict(fresh, mf.data(), sf.data());
    for (int c = 0; c < m; ++c) {
      ASSERT_NEAR(mr[c], mf[c], 1e-9) << "after sample " << i;
      ASSERT_NEAR(sr[c], sf[c], 1e-9) << "after sample " << i;
    }
  }
  for (int c = 0; c < m; c += 17) {
    const Posterior ref = dense_posterior(x, y, grid[c], 2.5, 1.0, 1e-6);
    EXPECT_NEAR(mr[c], ref.mean, 1e-6);
    EXPECT_NEAR(sr[c], ref.sd, 1e-6);
  }
}

TEST(GaussianProcess, PredictAfterAddWithoutFitUsesLastFittedLengthScale) {
  std::vector<Cell> x;
  std::vector<double> y;
  smooth_data(20, 9, &x, &y);
  GaussianProcess gp(fitting_config(1.0, 0.1, 40.0));
  for (int i = 0; i < 19; ++i) gp.add(x[i], y[i]);
  const double ls = gp.fit().length_scale;
  ASSERT_NE(ls, 1.0);
  gp.add(x[19], y[19]);  // no refit
  EXPECT_EQ(gp.length_scale(), ls);
  double mean = 0, sd = 0;
  for (Cell q : {Cell{5, 5}, Cell{20, 20}, x[19]}) {
    predict_one(gp, q, &mean, &sd);
    const Posterior ref = dense_posterior(x, y, q, ls, 1.0, 1e-6);
    EXPECT_NEAR(mean, ref.mean, 1e-6);
    EXPECT_NEAR(sd, ref.sd, 1e-6);
  }
}

TEST(GaussianProcess, DuplicateCellOverwritesValueAndKeepsSize) {
  GaussianProcess gp(fixed_config(2.0));
  EXPECT_TRUE(gp.add({1, 1}, 0.5));
  EXPECT_TRUE(gp.add({4, 1}, 0.1));
  EXPECT_FALSE(gp.add({1, 1}, -0.7));
  EXPECT_EQ(gp.size(), 2);
  EXPECT_EQ(gp.targets()[0], -0.7);
  EXPECT_EQ(gp.inputs()[0], (Cell{1, 1}));
  double mean = 0, sd = 0;
  predict_one(gp, {2, 2}, &mean, &sd);
  const Posterior ref = dense_posterior({{1, 1}, {4, 1}}, {-0.7, 0.1}, {2, 2}, 2.0, 1.0, 1e-6);
  EXPECT_NEAR(mean, ref.mean, 1e-9);
  EXPECT_NEAR(sd, ref.sd, 1e-9);
}

TEST(GaussianProcess, PosteriorVarianceShrinksNearSamples) {
  GaussianProcess gp(fixed_config(3.0));
  gp.add({10, 10}, 1.0);
  gp.add({20, 10}, 0.5);
  std::vector<Cell> line;
  for (int xx = 20; xx <= 30; ++xx) line.push_back({xx, 10});
  GpQuery q(line);
  std::vector<double> mean(line.size()), sd(line.size());
  gp.predict(q, mean.data(), sd.data());
  EXPECT_LT(sd[0], 2e-3);  // at the sample: ~sqrt(noise)
  for (std::size_t i = 1; i < line.size(); ++i) {
    EXPECT_GT(sd[i], sd[i - 1]) << "std must grow with the distance from the sample";
    EXPECT_LE(sd[i], 1.0 + 1e-12);
  }
  EXPECT_NEAR(sd.back(), 1.0, 1e-4);
  // Between the two samples the std is below the prior: 1 - 2 k^2 approximately.
  double m = 0, s = 0;
  predict_one(gp, {15, 10}, &m, &s);
  EXPECT_LT(s, 0.95);
  EXPECT_GT(m, 0.0);
}

TEST(GaussianProcess, ClearReturnsToThePriorAndInitialLengthScale) {
  std::vector<Cell> x;
  std::vector<double> y;
  smooth_data(15, 2, &x, &y);
  GaussianProcess gp(fitting_config(1.0, 0.1, 40.0));
  for (std::size_t i = 0; i < x.size(); ++i) gp.add(x[i], y[i]);
  ASSERT_NE(gp.fit().length_scale, 1.0);
  GpQuery q({{3, 3}});
  double mean = 0, sd = 0;
  gp.predict(q, &mean, &sd);
  gp.clear();
  EXPECT_EQ(gp.size(), 0);
  EXPECT_EQ(gp.length_scale(), 1.0);
  gp.predict(q, &mean, &sd);
  EXPECT_EQ(mean, 0.0);
  EXPECT_EQ(sd, 1.0);
  // After clear the (reused) query gives the posterior of the new data only.
  gp.add({3, 4}, 0.6);
  gp.predict(q, &mean, &sd);
  const Posterior ref = dense_posterior({{3, 4}}, {0.6}, {3, 3}, 1.0, 1.0, 1e-6);
  EXPECT_NEAR(mean, ref.mean, 1e-12);
  EXPECT_NEAR(sd, ref.sd, 1e-12);
}

TEST(GaussianProcess, QueryReusedOnAnotherProcessGivesThatProcessPosterior) {
  // A GpQuery is a set of cells plus a cache; nothing in the API ties it to one process.
  GaussianProcess a(fixed_config(2.0)), b(fixed_config(2.0));
  a.add({0, 0}, 1.0);
  b.add({6, 0}, -1.0);
  GpQuery q({{1, 0}});
  double ma = 0, sa = 0, mb = 0, sb = 0;
  a.predict(q, &ma, &sa);
  b.predict(q, &mb, &sb);
  const Posterior ref = dense_posterior({{6, 0}}, {-1.0}, {1, 0}, 2.0, 1.0, 1e-6);
  EXPECT_NEAR(mb, ref.mean, 1e-9);
  EXPECT_NEAR(sb, ref.sd, 1e-9);
}

TEST(GaussianProcess, InvalidConfigIsRejected) {
  GpConfig c;
  c.length_scale = 20.0;  // above the default max of 10
  EXPECT_THROW(GaussianProcess{c}, std::invalid_argument);
  GpConfig n;
  n.noise = 0.0;
  EXPECT_THROW(GaussianProcess{n}, std::invalid_argument);
  GpConfig ok;
  EXPECT_TRUE(ok.validate().empty());
}

}  // namespace
}  // namespace aquafel

namespace aquafel {
namespace {

// A boat sweeping a 40 x 40 lake in lanes 4 cells apart, sampling every 4 cells, while the field
// drifts: 200 samples over 800 units of clock.
std::vector<Sample> sweep(const GroundTruth& truth, int passes) {
  std::vector<Sample> out;
  double clock = 0.0;
  for (int pass = 0; pass < passes; ++pass)
    for (int lane = 0; lane < 10; ++lane)
      for (int i = 0; i < 40; i += 4) {
        const int x = lane % 2 ? 39 - i : i, y = 2 + 4 * lane;
        Sample s;
        s.seq = out.size();
        s.position = {x + 0.5, y + 0.5};
        s.clock = clock;
        s.value = truth.sample_at(s.position, clock);
        out.push_back(s);
        clock += 4.0;
      }
  return out;
}

GpConfig drift_gp() {
  GpConfig g;
  g.length_scale = g.length_scale_max = 8.0;
  g.length_scale_min = 1.0;
  g.drift_max = 0.05;
  g.drift_speeds = 5;
  g.drift_headings = 16;
  return g;
}

TEST(Drift, EstimateRecoversTheDriftOfAMovingFieldAndNoneOfAStillOne) {
  const LakeMap map = test::rectangle_map(40, 40);
  const std::vector<ShekelPeak> peaks{{12.0, 14.0, 30.0}, {28.0, 26.0, 40.0}};
  const Vec2 v{0.02 * std::sin(M_PI / 4), -0.02 * std::cos(M_PI / 4)};  // north-east, 0.02 cells per clock
  const auto moving = sweep(shekel_truth(map, peaks, v), 2);               // 800 clock units: 16 cells
  double gain = 0.0;
  const Vec2 e = estimate_drift(moving, drift_gp(), 6.0, &gain);
  EXPECT_NEAR(e.x, v.x, 0.006) << e.x << ", " << e.y;
  EXPECT_NEAR(e.y, v.y, 0.006) << e.x << ", " << e.y;
  EXPECT_GT(gain, 0.0);
  const auto still = sweep(shekel_truth(map, peaks), 2);
  const Vec2 z = estimate_drift(still, drift_gp(), 6.0);
  EXPECT_LT(z.norm(), 0.006) << z.x << ", " << z.y;
  EXPECT_EQ(estimate_drift({moving.begin(), moving.begin() + 3}, drift_gp(), 6.0), Vec2{});  // too few
}

// The profile is the gain at every grid point, in drift_grid_velocity's order: its best point is
// where the refinement started, and one learner's evidence fuses to its own estimate.
TEST(Drift, TheProfileHoldsEveryGridPointsGainAndOneLearnerFusesToItsEstimate) {
  const LakeMap map = test::rectangle_map(40, 40);
  const std::vector<ShekelPeak> peaks{{12.0, 14.0, 30.0}, {28.0, 26.0, 40.0}};
  const Vec2 v{0.02 * std::sin(M_PI / 4), -0.02 * std::cos(M_PI / 4)};
  const auto moving = sweep(shekel_truth(map, peaks, v), 2);
  const GpConfig gp = drift_gp();
  double gain = 0.0;
  std::vector<float> profile;
  const Vec2 e = estimate_drift(moving, gp, 6.0, &gain, &profile);
  ASSERT_EQ(profile.size(), drift_grid_size(gp));
  ASSERT_EQ(profile.size(), 80u);
  const std::size_t best = static_cast<std::size_t>(std::max_element(profile.begin(), profile.end()) - profile.begin());
  EXPECT_LT((drift_grid_velocity(gp, best) - v).norm(), 1e-9) << "the true current lies on this grid";
  EXPECT_LE(profile[best], gain * (1 + 1e-6));  // the refinement only gains
  double fused_gain = 0.0;
  const Vec2 f = fuse_drift(gp, {{e, gain, &profile}}, &fused_gain);
  EXPECT_LT((f - e).norm(), 1e-15);
  EXPECT_NEAR(fused_gain, gain, 1e-9);  // the estimate's own gain
  estimate_drift({moving.begin(), moving.begin() + 3}, gp, 6.0, nullptr, &profile);
  EXPECT_TRUE(profile.empty());  // too few samples: no evidence
}

// Federated learners see disjoint samples: the sum of their profiles (a composite likelihood)
// decides, so a strong spurious learner loses to two that agree, and evidence too weak in every
// learner alone counts once summed.
TEST(Drift, FusedProfilesOutvoteAStrongSpuriousLearner) {
  const GpConfig gp = drift_gp();
  const std::size_t n = drift_grid_size(gp), spurious = 7, truth = 42;
  std::vector<float> a(n, -10.0f), b(n, -10.0f), c(n, -10.0f);
  a[spurious] = 40.0f, a[truth] = 5.0f;
  b[truth] = 25.0f, c[truth] = 20.0f;
  const Vec2 g = drift_grid_velocity(gp, truth), off{0.001, 0.0};
  double gain = 0.0;
  const Vec2 v = fuse_drift(gp, {{drift_grid_velocity(gp, spurious), 40.0, &a}, {g + off, 25.0, &b}, {g - off, 20.0, &c}}, &gain);
  // The gain-weighted mean of the refined estimates near the summed best (not the spurious one).
  EXPECT_NEAR(v.x, g.x + off.x * 5.0 / 45.0, 1e-12);
  EXPECT_NEAR(v.y, g.y, 1e-12);
  EXPECT_DOUBLE_EQ(gain, 50.0);
  // Each alone below the threshold, together above it: the grid point itself.
  std::vector<float> w1(n, -1.0f), w2(n, -1.0f);
  w1[truth] = 3.0f, w2[truth] = 3.0f;
  EXPECT_EQ(fuse_drift(gp, {{Vec2{}, 0.0, &w1}}), Vec2{});
  EXPECT_EQ(fuse_drift(gp, {{Vec2{}, 0.0, &w1}, {Vec2{}, 0.0, &w2}}), g);
  // Nothing reaches the threshold, or no usable profile: no current.
  const std::vector<float> flat(n, 1.0f), wrong_size(n + 1, 100.0f);
  EXPECT_EQ(fuse_drift(gp, {{g, 1.0, &flat}, {g, 1.0, &flat}}), Vec2{});
  EXPECT_EQ(fuse_drift(gp, {{g, 100.0, &wrong_size}, {g, 0.0, nullptr}}), Vec2{});
}

// The likelihood's peak is narrower than the grid's step: a slow current inside the first ring
// (every grid gain below zero, a lock-step run at 0.02 m/s), or a current between two headings
// whose best grid point is a neighbour beyond one step, is still the one the learners agree on.
TEST(Drift, LearnersThatAgreeOffTheGridFuseToTheirEstimate) {
  const GpConfig gp = drift_gp();
  const std::size_t n = drift_grid_size(gp);
  const double ds = gp.drift_max / gp.drift_speeds;
  auto velocity = [](double speed, double degrees) {
    return Vec2{speed * std::sin(degrees * M_PI / 180), -speed * std::cos(degrees * M_PI / 180)};
  };
  const std::vector<float> below(n, -30.0f);
  const Vec2 a = velocity(0.5 * ds, 45.0), b = velocity(0.5 * ds, 46.0);
  double gain = 0.0;
  const Vec2 slow = fuse_drift(gp, {{a, 250.0, &below}, {b, 224.0, &below}}, &gain);
  EXPECT_LT((slow - (a * 250.0 + b * 224.0) * (1.0 / 474.0)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(gain, 474.0);
  // 46.4 degrees at 0.5 ds, the summed best at (ds, 22.5): the estimates, not the grid point.
  std::vector<float> p(n, -50.0f);
  p[1] = 20.0f;  // (ds, 22.5 degrees)
  const Vec2 c = velocity(0.5 * ds, 46.4);
  EXPECT_LT((fuse_drift(gp, {{c, 149.0, &p}, {c, 74.0, &p}, {c, 43.0, &p}}) - c).norm(), 1e-12);
  // A lone estimate that the other learners' profiles reject around it is outvoted by none.
  std::vector<float> still(n, -40.0f);
  EXPECT_EQ(fuse_drift(gp, {{velocity(5 * ds, 90.0), 30.0, &p}, {Vec2{}, 0.0, &still}, {Vec2{}, 0.0, &still}}), Vec2{});
}

// Federated, the server saw the exploration (here the first pass over the whole lake) and each
// zone node the exploration and its zone's samples (the second pass's west or east half). Each
// half alone cannot tell the current from the field's shape; the nodes' learners, and their fused
// profiles, give the current of all samples.
TEST(Drift, ZoneNodesLearnersFuseToTheCurrentOfAllTheSamples) {
  const LakeMap map = test::rectangle_map(40, 40);
  const std::vector<ShekelPeak> peaks{{12.0, 14.0, 30.0}, {28.0, 26.0, 40.0}};
  const Vec2 v{0.02 * std::sin(M_PI / 4), -0.02 * std::cos(M_PI / 4)};
  const auto all = sweep(shekel_truth(map, peaks, v), 2);
  std::vector<Sample> west(all.begin(), all.begin() + 100), east = west;
  for (auto it = all.begin() + 100; it != all.end(); ++it) (it->position.x < 20 ? west : east).push_back(*it);
  const GpConfig gp = drift_gp();
  std::vector<std::vector<float>> profiles(2);
  std::vector<DriftEvidence> ev;
  for (std::size_t i = 0; i < 2; ++i) {
    double gain = 0.0;
    const Vec2 e = estimate_drift(i == 0 ? west : east, gp, 6.0, &gain, &profiles[i]);
    ev.push_back({e, gain, &profiles[i]});
  }
  const Vec2 f = fuse_drift(gp, ev);
  EXPECT_NEAR(f.x, v.x, 0.006) << f.x << ", " << f.y;
  EXPECT_NEAR(f.y, v.y, 0.006) << f.x << ", " << f.y;
  // The zones' own samples alone (each location seen once) do not pin it.
  std::vector<Sample> half(west.begin() + 100, west.end());
  EXPECT_GT((estimate_drift(half, gp, 6.0) - v).norm(), 0.006);
}

// The final models ask for a fresh estimate; asked again with no new sample (a zone node's
// repeated FINISH answer) the learner gives the same one, or a distributed mission's lake current
// differed from the in-process one (CI, DriftingTruthMissionMatchesInProcessRun...).
TEST(Drift, AFreshEstimateAskedTwiceIsTheSame) {
  const LakeMap map = test::rectangle_map(40, 40);
  const std::vector<ShekelPeak> peaks{{12.0, 14.0, 30.0}, {28.0, 26.0, 40.0}};
  const Vec2 v{0.02 * std::sin(M_PI / 4), -0.02 * std::cos(M_PI / 4)};
  const auto samples = sweep(shekel_truth(map, peaks, v), 2);
  GpConfig aware = drift_gp();
  aware.drift_estimate = true;
  Learner l(map, aware);
  for (std::size_t i = 0; i + 2 < samples.size(); ++i) l.add(samples[i]);
  l.add_and_fit(samples[samples.size() - 2]);
  // Held: a drift a little off the estimate, not worse by the test's margin; one more sample.
  l.impose_drift(l.drift() + Vec2{1e-6, 0.0}, 0.0);
  l.add(samples.back());
  DriftEstimate first, again;
  EXPECT_FALSE(l.refresh_drift(&first));  // not clearly better: the model keeps its drift
  EXPECT_FALSE(first.drift == l.drift());  // which is not the fresh estimate
  EXPECT_FALSE(l.refresh_drift(&again));
  EXPECT_EQ(first.drift, again.drift);
  EXPECT_EQ(first.gain, again.gain);
  EXPECT_EQ(first.profile, again.profile);
  EXPECT_EQ(first.profile.size(), drift_grid_size(aware));
}

TEST(Drift, ALearnerThatEstimatesTheDriftMapsTheFieldWhereItIsNow) {
  const LakeMap map = test::rectangle_map(40, 40);
  const std::vector<ShekelPeak> peaks{{12.0, 14.0, 30.0}, {28.0, 26.0, 40.0}};
  const Vec2 v{0.02 * std::sin(M_PI / 4), -0.02 * std::cos(M_PI / 4)};
  const GroundTruth truth = shekel_truth(map, peaks, v);
  const auto samples = sweep(truth, 2);
  GpConfig aware = drift_gp();
  aware.drift_estimate = true;
  Learner still(map, drift_gp()), moving(map, aware);
  for (const Sample& s : samples) {
    still.add_and_fit(s);
    moving.add_and_fit(s);
  }
  EXPECT_DOUBLE_EQ(moving.clock(), samples.back().clock);
  EXPECT_NEAR(moving.drift().x, v.x, 0.006);
  EXPECT_NEAR(moving.drift().y, v.y, 0.006);
  EXPECT_EQ(still.drift(), Vec2{});
  const auto now = truth.at_clock(samples.back().clock).on_water(map);
  std::vector<double> ms, ss, mm, sm;
  still.predict_lake(ms, ss);
  moving.predict_lake(mm, sm);
  auto mse = [&](const std::vector<double>& m) {
    double e = 0.0;
    for (std::size_t i = 0; i < m.size(); ++i) e += (m[i] - now[i]) * (m[i] - now[i]);
    return e / static_cast<double>(m.size());
  };
  EXPECT_LT(mse(mm), 0.5 * mse(ms)) << "drift-aware " << mse(mm) << ", static " << mse(ms);
  aware.backend = GpBackend::kGmrf;
  EXPECT_FALSE(aware.validate().empty());
  EXPECT_THROW(Learner(map, aware), std::invalid_argument);
}

}  // namespace
}  // namespace aquafel
