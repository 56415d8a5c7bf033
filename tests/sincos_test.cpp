// fulcrum::sinCos (engine/include/fulcrum/engine/sincos.h) against the C
// library's sin and cos, and its exact values.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "fulcrum/engine/sincos.h"

namespace {

// |a - b| in units in the last place of b.
double ulps(double a, double b) {
  if (a == b) return 0.0;
  const double u = std::nextafter(std::fabs(b), std::numeric_limits<double>::infinity()) - std::fabs(b);
  return std::fabs(a - b) / u;
}

struct MaxUlps {
  double sin = 0.0, cos = 0.0;
  void add(double x) {
    double s, c;
    fulcrum::sinCos(x, s, c);
    sin = std::max(sin, ulps(s, std::sin(x)));
    cos = std::max(cos, ulps(c, std::cos(x)));
  }
};

MaxUlps uniform(double half_width, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-half_width, half_width);
  MaxUlps m;
  for (int i = 0; i < n; ++i) m.add(U(rng));
  return m;
}

TEST(SinCos, WithinOneUlpOfLibmForJointAngles) {
  const MaxUlps a = uniform(4.0 * M_PI, 500000, 1);
  EXPECT_LE(a.sin, 1.0);
  EXPECT_LE(a.cos, 1.0);
  const MaxUlps b = uniform(100.0, 500000, 2);
  EXPECT_LE(b.sin, 1.0);
  EXPECT_LE(b.cos, 1.0);
}

TEST(SinCos, WithinTwoUlpsUpToTwoToThe19) {
  const MaxUlps a = uniform(1e4, 500000, 3);
  EXPECT_LE(a.sin, 2.0);
  EXPECT_LE(a.cos, 2.0);
  const MaxUlps b = uniform(0x1p19 * (1.0 - 0x1p-30), 500000, 4);
  EXPECT_LE(b.sin, 2.0);
  EXPECT_LE(b.cos, 2.0);
}

// Where one of them is near zero, the reduction's error is what counts.
TEST(SinCos, NextToTheMultiplesOfHalfPi) {
  MaxUlps m;
  for (int k = -200000; k <= 200000; ++k) {
    double x = k * (M_PI / 2.0);
    for (int step = 0; step < 3; ++step) {
      m.add(x);
      m.add(-x);
      x = std::nextafter(x, std::numeric_limits<double>::infinity());
    }
  }
  EXPECT_LE(m.sin, 1.0);
  EXPECT_LE(m.cos, 1.0);
}

TEST(SinCos, ExactValuesAndOddEven) {
  double s, c;
  fulcrum::sinCos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_FALSE(std::signbit(s));
  EXPECT_EQ(c, 1.0);
  fulcrum::sinCos(-0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_TRUE(std::signbit(s));
  EXPECT_EQ(c, 1.0);
  fulcrum::sinCos(1e-300, s, c);
  EXPECT_EQ(s, 1e-300);
  EXPECT_EQ(c, 1.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0.0, 50.0);
  for (int i = 0; i < 10000; ++i) {
    const double x = U(rng);
    double s1, c1, s2, c2;
    fulcrum::sinCos(x, s1, c1);
    fulcrum::sinCos(-x, s2, c2);
    ASSERT_EQ(s2, -s1) << x;
    ASSERT_EQ(c2, c1) << x;
  }
}

TEST(SinCos, LargeAndNonFiniteFallBackToLibm) {
  double s, c;
  for (double x : {0x1p19, -0x1p19, 1e6, 1e300}) {
    fulcrum::sinCos(x, s, c);
    EXPECT_EQ(s, std::sin(x)) << x;
    EXPECT_EQ(c, std::cos(x)) << x;
  }
  fulcrum::sinCos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  fulcrum::sinCos(std::numeric_limits<double>::infinity(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

}  // namespace
