#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "graspga/core/random.hpp"

namespace graspga {
namespace {

TEST(Random, PolarNormalIsAStandardNormal) {
  Rng rng(11);
  PolarNormal normal;
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = normal(rng);
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond2 += std::abs(x) > 2;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(sum4 / n, 3.0, 0.06);
  EXPECT_NEAR(static_cast<double>(beyond2) / n, 0.0455, 0.002);  // P(|x| > 2)
}

TEST(Random, CanonicalIsInTheUnitInterval) {
  Rng rng(3);
  for (int i = 0; i < 100000; ++i) {
    const double u = canonical01(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

#if defined(__GLIBCXX__)
// The refinement's streams were drawn with libstdc++'s std::normal_distribution before; the
// project's own PolarNormal gives the same numbers there (and the same anywhere else).
TEST(Random, PolarNormalEqualsLibstdcxxNormalDistribution) {
  Rng a(42), b(42);
  PolarNormal mine;
  std::normal_distribution<double> theirs(0.0, 1.0);
  for (int i = 0; i < 100000; ++i) ASSERT_EQ(mine(a), theirs(b)) << i;
}
#endif

}  // namespace
}  // namespace graspga
