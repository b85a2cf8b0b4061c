#include "aquafel/core/gmrf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "aquafel/core/learner.hpp"
#include "test_maps.hpp"

namespace aquafel {
namespace {

GmrfConfig fixed_gmrf(double range, GmrfUpdate update = GmrfUpdate::kRefactor) {
  GmrfConfig c;
  c.range = range;
  c.range_min = 0.5;
  c.range_max = 50.0;
  c.optimise = false;
  c.fit_variance = false;
  c.update = update;
  return c;
}

/// An irregular lake: an ellipse with a one-cell inlet on the west and an island.
LakeMap irregular_map() {
  return test::map_from(16, 12, [](int x, int y) {
    const double u = (x + 0.5 - 9.0) / 6.5, v = (y + 0.5 - 6.0) / 5.0;
    if (x == 6 && y == 6) return false;           // island
    if (y == 5 && x >= 0 && x <= 3) return true;  // inlet
    return u * u + v * v <= 1.0;
  });
}

/// Portable normal draws (Box-Muller on the raw engine output).
std::vector<double> normals(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto unit = [&]() { return (double(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0); };
  std::vector<double> z(n);
  for (double& v : z) v = std::sqrt(-2.0 * std::log(unit())) * std::cos(6.283185307179586 * unit());
  return z;
}

TEST(Gmrf, TakahashiMatchesDenseInverse) {
  const LakeMap map = irregular_map();
  for (GmrfUpdate u : {GmrfUpdate::kRefactor, GmrfUpdate::kUpdown}) {
    Gmrf g(map, fixed_gmrf(4.0, u));
    for (int k : {0, 7, 30, 55, map.num_water() - 1}) g.add(k, 0.1 * k);
    std::vector<double> sd(map.num_water());
    g.stddev(sd.data());
    const Eigen::MatrixXd cov = Eigen::MatrixXd(g.posterior_precision()).inverse();
    for (int i = 0; i < map.num_water(); ++i)
      EXPECT_NEAR(sd[i] * sd[i], cov(i, i), 1e-8 * cov(i, i)) << "cell " << i;
  }
}

TEST(Gmrf, MeanMatchesDenseSolve) {
  const LakeMap map = irregular_map();
  Gmrf g(map, fixed_gmrf(6.0));
  const std::vector<int> obs{3, 20, 41, 77};
  Eigen::VectorXd b = Eigen::VectorXd::Zero(map.num_water());
  for (int k : obs) {
    g.add(k, std::sin(0.3 * k));
    b[k] = std::sin(0.3 * k) / (g.config().noise / g.config().variance);
  }
  std::vector<double> mean(map.num_water());
  g.mean(mean.data());
  // P = (Q1 + A^T A / r) / variance; mu = (Q1 + A^T A / r)^-1 A^T y / r.
  const Eigen::VectorXd mu =
      Eigen::MatrixXd(g.posterior_precision()).ldlt().solve(b) / g.variance();
  for (int i = 0; i < map.num_water(); ++i) EXPECT_NEAR(mean[i], mu[i], 1e-8);
}

TEST(Gmrf, InteriorPriorVarianceIsTheConfiguredVariance) {
  const LakeMap map = test::rectangle_map(61, 61);
  GmrfConfig c = fixed_gmrf(6.0);
  c.variance = 2.0;
  Gmrf g(map, c);
  std::vector<double> sd(map.num_water());
  g.stddev(sd.data());
  const double centre = sd[map.water_index({30, 30})];
  EXPECT_NEAR(centre * centre, 2.0, 0.02 * 2.0);
}

TEST(Gmrf, ShoreVarianceIsInflatedByTheNeumannBoundary) {
  const LakeMap map = test::rectangle_map(61, 61);
  Gmrf g(map, fixed_gmrf(6.0));
  std::vector<double> sd(map.num_water());
  g.stddev(sd.data());
  auto var = [&](Cell c) { return sd[map.water_index(c)] * sd[map.water_index(c)]; };
  const double interior = var({30, 30}), edge = var({30, 0}), corner = var({0, 0});
  EXPECT_GT(edge, 1.6 * interior);
  EXPECT_LT(edge, 2.6 * interior);
  EXPECT_GT(corner, 3.0 * interior);
  EXPECT_GT(corner, edge);
}

TEST(Gmrf, ALatticeBeyondTheShoreRemovesTheInflation) {
  const LakeMap map = test::rectangle_map(61, 61);
  GmrfConfig c = fixed_gmrf(6.0);
  c.extension = 12;  // twice the range
  Gmrf g(map, c);
  EXPECT_EQ(g.num_nodes(), (61 + 2 * 12) * (61 + 2 * 12));
  std::vector<double> sd(map.num_water());
  g.stddev(sd.data());
  auto var = [&](Cell at) { return sd[map.water_index(at)] * sd[map.water_index(at)]; };
  EXPECT_NEAR(var({30, 30}), 1.0, 0.02);
  EXPECT_NEAR(var({30, 0}), 1.0, 0.05);
  EXPECT_NEAR(var({0, 0}), 1.0, 0.1);
  // Samples and the mean stay on the water cells; extension nodes carry none.
  g.add(map.water_index({0, 0}), 0.5);
  std::vector<double> mean(map.num_water());
  g.mean(mean.data());
  EXPECT_NEAR(mean[map.water_index({0, 0})], 0.5, 1e-4);
  c.extension = -1;
  EXPECT_FALSE(c.validate().empty());
}

TEST(Gmrf, AnAbsorbingEdgeRemovesMostOfTheInflation) {
  const LakeMap map = test::rectangle_map(61, 61);
  GmrfConfig c = fixed_gmrf(6.0);
  c.edge = GmrfEdge::kAbsorbing;
  Gmrf g(map, c);
  std::vector<double> sd(map.num_water());
  g.stddev(sd.data());
  auto var = [&](Cell at) { return sd[map.water_index(at)] * sd[map.water_index(at)]; };
  const double interior = var({30, 30});
  std::printf("absorbing edge: variance interior %.3f, edge %.3f, corner %.3f\n", interior,
              var({30, 0}), var({0, 0}));
  EXPECT_NEAR(interior, 1.0, 0.02);
  // Neumann: 1.6-2.6x on the edge, > 3x in the corner (the test above).
  EXPECT_NEAR(var({30, 0}), interior, 0.25 * interior);
  EXPECT_NEAR(var({0, 0}), interior, 0.3 * interior);
}

TEST(Gmrf, AbsorbingPrecisionIsThePowerOfItsBase) {
  // (kappa^2 I + L + c M)^alpha with M the missing 4-neighbours and c = 1 - exp(-kappa),
  // assembled densely here, against the Gmrf's expansion in words of L and M; an irregular lake
  // extended by 2 cells, alpha 2 to 6.
  const LakeMap map = irregular_map();
  // The lattice's adjacency, from a Neumann alpha = 2 precision: (k2 I + L)^2 is negative
  // exactly between 4-neighbours (-2 k2 - deg_i - deg_j) and positive two steps apart.
  GmrfConfig n2 = fixed_gmrf(5.0);
  n2.extension = 2;
  const Eigen::MatrixXd q2(Gmrf(map, n2).posterior_precision());
  const int n = static_cast<int>(q2.rows());
  Eigen::MatrixXd lap = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd missing(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      if (i != j && q2(i, j) < 0) lap(i, j) = -1.0;
    lap(i, i) = -lap.row(i).sum();
    missing[i] = 4.0 - lap(i, i);
  }
  ASSERT_GT(missing.sum(), 0.0);
  for (int alpha = 2; alpha <= 6; ++alpha) {
    GmrfConfig c = n2;
    c.alpha = alpha;
    c.edge = GmrfEdge::kAbsorbing;
    const Eigen::MatrixXd p(Gmrf(map, c).posterior_precision());  // no samples: Q / variance
    ASSERT_EQ(p.rows(), n);
    const double kappa = std::sqrt(8.0 * (alpha - 1)) / 5.0;
    const Eigen::MatrixXd base = kappa * kappa * Eigen::MatrixXd::Identity(n, n) + lap +
                                 (1.0 - std::exp(-kappa)) * Eigen::MatrixXd(missing.asDiagonal());
    Eigen::MatrixXd want = Eigen::MatrixXd::Identity(n, n);
    for (int k = 0; k < alpha; ++k) want = want * base;
    want *= Gmrf::unit_tau(5.0, alpha) / c.variance;
    EXPECT_LT((p - want).cwiseAbs().maxCoeff(), 1e-9 * want.cwiseAbs().maxCoeff())
        << "alpha " << alpha;
  }
}

TEST(Gmrf, RefactorAndUpdownGiveTheSameResult) {
  const LakeMap map = test::ellipse_map(30, 24);
  Gmrf a(map, fixed_gmrf(5.0, GmrfUpdate::kRefactor));
  Gmrf b(map, fixed_gmrf(5.0, GmrfUpdate::kUpdown));
  const int n = map.num_water();
  std::vector<double> ma(n), mb(n), sa(n), sb(n);
  for (int k = 0; k < 12; ++k) {
    const int cell = (37 * k + 11) % n;
    a.add(cell, 0.05 * k);
    b.add(cell, 0.05 * k);
    a.mean(ma.data());
    b.mean(mb.data());
    a.stddev(sa.data());
    b.stddev(sb.data());
    for (int i = 0; i < n; ++i) {
      ASSERT_NEAR(ma[i], mb[i], 1e-9) << "sample " << k << " cell " << i;
      ASSERT_NEAR(sa[i], sb[i], 1e-9) << "sample " << k << " cell " << i;
    }
  }
}

TEST(Gmrf, MlIiPicksASensibleRangeOnDataFromThePrior) {
  const LakeMap map = test::rectangle_map(60, 60);
  const double truth = 10.0;
  Gmrf prior(map, fixed_gmrf(truth));
  // x ~ N(0, Q^-1): x = L^-T z with Q = L L^T (natural ordering).
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> llt(
      prior.posterior_precision());
  ASSERT_EQ(llt.info(), Eigen::Success);
  const std::vector<double> z = normals(map.num_water(), 7);
  const Eigen::VectorXd x =
      llt.matrixU().solve(Eigen::Map<const Eigen::VectorXd>(z.data(), map.num_water()));
  GmrfConfig c;
  c.range = 10.0;
  c.range_min = 1.0;
  c.range_max = 60.0;
  Gmrf g(map, c);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 400; ++k) {
    const int cell = int(rng() % std::uint64_t(map.num_water()));
    g.add(cell, x[cell]);
  }
  const GmrfFit f = g.fit();
  EXPECT_EQ(f.status, FitStatus::kConverged);
  EXPECT_GT(f.range, 0.6 * truth);
  EXPECT_LT(f.range, 1.6 * truth);
  EXPECT_GT(f.variance, 0.5);
  EXPECT_LT(f.variance, 2.0);
  // The search found the best of its points: nearby ranges are no better.
  double l_lo = 0, l_hi = 0;
  ASSERT_TRUE(g.log_likelihood(f.range * 0.8, &l_lo, nullptr));
  ASSERT_TRUE(g.log_likelihood(f.range * 1.25, &l_hi, nullptr));
  EXPECT_GE(f.log_marginal_likelihood, l_lo);
  EXPECT_GE(f.log_marginal_likelihood, l_hi);
  // A warm-started refit after more samples agrees with a cold fit on the same data.
  GmrfConfig cold_config = c;
  cold_config.warm_start = false;
  Gmrf cold(map, cold_config);
  std::mt19937_64 rng2(3);
  for (int k = 0; k < 420; ++k) {
    const int cell = int(rng2() % std::uint64_t(map.num_water()));
    if (k >= 400) g.add(cell, x[cell]);
    cold.add(cell, x[cell]);
  }
  const GmrfFit warm = g.fit(), full = cold.fit();
  EXPECT_LT(warm.evaluations, full.evaluations);
  EXPECT_NEAR(std::log(warm.range), std::log(full.range), 2.0 * c.log_range_tolerance);
}

TEST(Gmrf, LearnerBackendsBothInterpolateAndShrinkVarianceNearSamples) {
  const LakeMap map = test::ellipse_map(40, 30);
  for (GpBackend backend : {GpBackend::kDense, GpBackend::kGmrf}) {
    GpConfig gp;
    gp.backend = backend;
    Learner learner(map, gp);
    const std::vector<Cell> at{{10, 15}, {20, 10}, {28, 18}, {18, 22}};
    for (std::size_t k = 0; k < at.size(); ++k) {
      Sample s;
      s.position = centre_of(at[k]);
      s.value = 0.2 * double(k + 1);
      learner.add_and_fit(s);
    }
    EXPECT_EQ(learner.num_samples(), 4);
    EXPECT_EQ(learner.num_fits(), 4);
    EXPECT_GT(learner.length_scale(), 0.0);
    std::vector<double> mean, sd;
    learner.predict_lake(mean, sd);
    ASSERT_EQ(int(mean.size()), map.num_water());
    const std::vector<double> mean2 = learner.mean_on_lake();
    for (std::size_t k = 0; k < at.size(); ++k) {
      const int i = map.water_index(at[k]);
      EXPECT_NEAR(mean[i], 0.2 * double(k + 1), 1e-2) << to_string(backend);
      EXPECT_NEAR(mean2[i], mean[i], 1e-12);
      EXPECT_LT(sd[i], 0.05) << to_string(backend);
    }
    // Farther from a sample, more uncertain (2 and 4 cells west of the first one).
    const double s1 = sd[map.water_index({8, 15})], s2 = sd[map.water_index({6, 15})];
    EXPECT_LT(sd[map.water_index(at[0])], s1) << to_string(backend);
    EXPECT_LT(s1, s2) << to_string(backend);
    const Learner::Maxima m = learner.update_maxima();
    EXPECT_GE(m.max_mean, 0);
    EXPECT_GE(m.max_uncertainty, 0);
  }
}

TEST(Gmrf, TakahashiMatchesDenseInverseForHigherAlphaAndACoarseMesh) {
  // alpha = 3 on the cells, and alpha = 2 on a mesh of spacing 2 (bilinear weights): the cell
  // variances diag(A P^-1 A^T) and the means A P^-1 A^T y / r against dense linear algebra.
  const LakeMap map = test::ellipse_map(30, 24);
  for (int variant = 0; variant < 3; ++variant) {
    GmrfConfig c = fixed_gmrf(6.0, variant == 2 ? GmrfUpdate::kUpdown : GmrfUpdate::kRefactor);
    c.alpha = variant == 0 ? 3 : 2;
    c.mesh_spacing = variant == 0 ? 1 : 2;
    Gmrf g(map, c);
    EXPECT_EQ(g.mesh_spacing(), c.mesh_spacing);
    if (variant > 0) {
      EXPECT_LT(g.num_nodes(), map.num_water() / 2);
    }
    const int n = map.num_water();
    const Eigen::MatrixXd a = Eigen::MatrixXd(g.observation_matrix());
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
    std::vector<double> mean(n), sd(n);
    for (int k : {3, 50, 101, 150, 222, 301, n - 2}) {
      g.add(k, std::cos(0.1 * k));
      y[k] = std::cos(0.1 * k);
      if (variant == 2) g.mean(mean.data());  // keeps the factor: the next add is an updown
    }
    g.mean(mean.data());
    g.stddev(sd.data());
    const Eigen::MatrixXd cov = Eigen::MatrixXd(g.posterior_precision()).inverse();
    const Eigen::MatrixXd cell_cov = a * cov * a.transpose();
    Eigen::VectorXd obs = Eigen::VectorXd::Zero(n);
    for (int k : {3, 50, 101, 150, 222, 301, n - 2}) obs[k] = 1.0;
    const double r = c.noise / c.variance;
    // mu = P1^-1 A^T y / r with P1 = variance * P (unit-variance posterior precision).
    const Eigen::VectorXd mu = a * (cov * (a.transpose() * (obs.asDiagonal() * y))) / r / g.variance();
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(sd[i] * sd[i], cell_cov(i, i), 1e-8 * cell_cov(i, i)) << variant << " cell " << i;
      EXPECT_NEAR(mean[i], mu[i], 1e-7) << variant << " cell " << i;
    }
  }
}

TEST(Gmrf, HigherAlphaInteriorPriorVarianceIsTheConfiguredVariance) {
  const LakeMap map = test::rectangle_map(61, 61);
  for (int alpha : {3, 4, 5, 6}) {
    GmrfConfig c = fixed_gmrf(8.0);
    c.alpha = alpha;
    Gmrf g(map, c);
    std::vector<double> sd(map.num_water());
    g.stddev(sd.data());
    const double centre = sd[map.water_index({30, 30})];
    EXPECT_NEAR(centre * centre, 1.0, 0.03) << "alpha " << alpha;
  }
}

TEST(Gmrf, ACoverLimitsTheFieldToItsCells) {
  const LakeMap map = test::ellipse_map(40, 30);
  std::vector<int> west;
  for (int w = 0; w < map.num_water(); ++w)
    if (map.water_cells()[w].x < 20) west.push_back(w);
  Gmrf g(map, fixed_gmrf(6.0), west);
  const int east = map.water_index({30, 15}), inside = map.water_index({10, 15});
  EXPECT_FALSE(g.covers(east));
  EXPECT_TRUE(g.covers(inside));
  EXPECT_FALSE(g.add(east, 5.0));  // ignored
  EXPECT_TRUE(g.add(inside, 0.7));
  EXPECT_EQ(g.size(), 1);
  std::vector<double> mean(map.num_water()), sd(map.num_water());
  g.mean(mean.data());
  g.stddev(sd.data());
  EXPECT_NEAR(mean[inside], 0.7, 1e-3);
  EXPECT_EQ(mean[east], 0.0);
  EXPECT_NEAR(sd[east], 1.0, 1e-12);  // the prior
  EXPECT_LT(sd[inside], 0.01);
}

/// The profile the learners use (alpha 3, range up to 40 cells) against the dense GP on the
/// same samples of a smooth field: stated tolerances on the mean and std over the lake.
TEST(Gmrf, LearnerMeanAndStdAreCloseToTheDenseGpOnASmallGrid) {
  const LakeMap map = test::ellipse_map(40, 30);
  auto field = [](Cell c) { return 0.5 + 0.4 * std::exp(-((c.x - 14.0) * (c.x - 14.0) + (c.y - 12.0) * (c.y - 12.0)) / 60.0); };
  std::vector<double> mean[2], sd[2];
  int b = 0;
  for (GpBackend backend : {GpBackend::kDense, GpBackend::kGmrf}) {
    GpConfig gp;
    gp.backend = backend;
    Learner learner(map, gp);
    for (const Cell& c : map.water_cells())
      if (c.x % 4 == 1 && c.y % 4 == 1) {
        Sample s;
        s.position = centre_of(c);
        s.value = field(c);
        learner.add_and_fit(s);
      }
    learner.predict_lake(mean[b], sd[b]);
    ++b;
  }
  double worst_mean = 0, worst_sd = 0, mse[2] = {0, 0};
  for (int i = 0; i < map.num_water(); ++i) {
    worst_mean = std::max(worst_mean, std::abs(mean[0][i] - mean[1][i]));
    worst_sd = std::max(worst_sd, std::abs(sd[0][i] - sd[1][i]));
    for (int k = 0; k < 2; ++k) mse[k] += std::pow(mean[k][i] - field(map.water_cells()[i]), 2);
  }
  EXPECT_LT(worst_mean, 0.05);
  EXPECT_LT(worst_sd, 0.25);
  EXPECT_LT(mse[1], 3.0 * mse[0]);
  std::printf("gmrf vs dense: max |mean diff| %.4f, max |sd diff| %.4f, mse %.2e vs %.2e\n",
              worst_mean, worst_sd, mse[1] / map.num_water(), mse[0] / map.num_water());
}

}  // namespace
}  // namespace aquafel
