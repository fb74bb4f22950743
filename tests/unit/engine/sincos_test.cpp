// The inline sine/cosine (src/engine/sincos.hpp) against libm.
#include "engine/sincos.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

namespace hrimpact::detail {
namespace {

// Distance in units in the last place (of the reference value).
double Ulps(double got, double ref) {
  if (got == ref) return 0;
  const double ulp =
      std::nextafter(std::fabs(ref), std::numeric_limits<double>::infinity()) - std::fabs(ref);
  return std::fabs(got - ref) / ulp;
}

TEST(SinCos, WithinTwoUlpOnTheKernelRange) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> uni(-0.78539816339744830962, 0.78539816339744830962);
  double worst_s = 0, worst_c = 0;
  for (int i = 0; i < 200000; ++i) {
    // Mix uniform angles with tiny ones (relative accuracy near 0).
    const double x = i % 4 == 0 ? uni(rng) * std::pow(10.0, -(i % 13)) : uni(rng);
    double s, c;
    SinCos(x, s, c);
    worst_s = std::max(worst_s, Ulps(s, std::sin(x)));
    worst_c = std::max(worst_c, Ulps(c, std::cos(x)));
  }
  EXPECT_LE(worst_s, 2.0);
  EXPECT_LE(worst_c, 2.0);
}

TEST(SinCos, ReducedRangeAbsoluteError) {
  std::mt19937_64 rng(777);
  for (double range : {2.0, 10.0, 1e3, 1e5}) {
    std::uniform_real_distribution<double> uni(-range, range);
    double worst = 0;
    for (int i = 0; i < 50000; ++i) {
      const double x = uni(rng);
      double s, c;
      SinCos(x, s, c);
      worst = std::max({worst, std::fabs(s - std::sin(x)), std::fabs(c - std::cos(x))});
    }
    EXPECT_LE(worst, 4e-16) << "range " << range;
  }
}

TEST(SinCos, ExactPointsAndSpecialValues) {
  double s, c;
  SinCos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  SinCos(-0.0, s, c);
  EXPECT_TRUE(std::signbit(s));  // sin(-0) = -0
  // Quadrant boundaries: near ±π/2, ±π the reduction picks the right branch.
  for (double x : {1.5707963267948966, -1.5707963267948966, 3.141592653589793, -3.141592653589793,
                   4.71238898038469, 0.7853981633974484, 0.7853981633974485}) {
    SinCos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 4e-16) << x;
    EXPECT_NEAR(c, std::cos(x), 4e-16) << x;
  }
  SinCos(1e9, s, c);  // beyond the reduction: libm
  EXPECT_EQ(s, std::sin(1e9));
  EXPECT_EQ(c, std::cos(1e9));
  SinCos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  SinCos(std::numeric_limits<double>::infinity(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

}  // namespace
}  // namespace hrimpact::detail
