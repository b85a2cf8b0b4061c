// The tables' statistics (aquafel::eval, Student t from Boost.Math) against printed tables.
#include "aquafel/eval/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace aquafel {
namespace {

TEST(Statistics, StudentTQuantileMatchesTables) {
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.262157162798205, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736174705, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.042272456301238, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.995, 4), 4.604094871415897, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.025, 9), -2.262157162798205, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.5, 5), 0.0, 1e-12);
  EXPECT_THROW(student_t_quantile(0.975, 0), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(1.0, 3), std::invalid_argument);
}

TEST(Statistics, SummaryOfTenValues) {
  const Summary s = summarise({1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  const double sd = std::sqrt(82.5 / 9.0);  // ddof = 1
  EXPECT_EQ(s.n, 10);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_NEAR(s.sd, sd, 1e-14);
  EXPECT_NEAR(s.pm, 1.96 * sd, 1e-14);
  const double half = 2.262157 * sd / std::sqrt(10.0);
  EXPECT_NEAR(s.ci_lo, 5.5 - half, 1e-6);
  EXPECT_NEAR(s.ci_hi, 5.5 + half, 1e-6);
}

TEST(Statistics, SummaryOfTwoValuesUsesOneDegreeOfFreedom) {
  const Summary s = summarise({1.0, 3.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_NEAR(s.sd, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(s.ci_lo, 2.0 - 12.706204736174705, 1e-7);
  EXPECT_NEAR(s.ci_hi, 2.0 + 12.706204736174705, 1e-7);
}

TEST(Statistics, SummaryOfOneOrNoValue) {
  const Summary one = summarise({4.2});
  EXPECT_EQ(one.n, 1);
  EXPECT_DOUBLE_EQ(one.mean, 4.2);
  EXPECT_EQ(one.sd, 0.0);
  EXPECT_EQ(one.pm, 0.0);
  EXPECT_DOUBLE_EQ(one.ci_lo, 4.2);
  EXPECT_DOUBLE_EQ(one.ci_hi, 4.2);
  const Summary none = summarise({});
  EXPECT_EQ(none.n, 0);
  EXPECT_EQ(none.mean, 0.0);
}

}  // namespace
}  // namespace aquafel
