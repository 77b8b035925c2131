// Linear eigen-analysis of eq 5 against the closed form and the paper's section 4.2.1.
#include <gtest/gtest.h>

#include <cmath>

#include "vibrodrill/analysis.hpp"

using namespace vibrodrill;

// Fact: the undamped normal frequencies solve m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0.
TEST(Analysis, UndampedFrequenciesSolveTheCharacteristicEquation) {
  Params p;
  const double a = p.m1 * p.m2, b = -(p.m1 * p.k2 + p.m2 * (p.k1 + p.k2)), c = p.k1 * p.k2;
  const double d = std::sqrt(b * b - 4 * a * c);
  const LinearAnalysis la = linear_analysis(p);
  EXPECT_NEAR(la.undamped[0], std::sqrt((-b + d) / (2 * a)), 1e-10);
  EXPECT_NEAR(la.undamped[1], std::sqrt((-b - d) / (2 * a)), 1e-10);
  // The paper reports 29.34 and 15.97 rad/s (section 4.2.1): within 0.2 %.
  EXPECT_NEAR(la.undamped[0], 29.34, 0.002 * 29.34);
  EXPECT_NEAR(la.undamped[1], 15.97, 0.002 * 15.97);
  EXPECT_DOUBLE_EQ(la.omega1, 25.0);
  EXPECT_NEAR(la.omega2, 18.75, 1e-3);
  EXPECT_NEAR(la.ratio, 0.75, 1e-4);
  EXPECT_NEAR(la.omega_bit_partial, std::sqrt((p.k1 + p.k2) / p.m1), 1e-12);
}

// Fact: light damping lowers each frequency slightly and gives positive damping ratios; c2 = 0 gives the
// undamped values.
TEST(Analysis, DampedFrequencies) {
  Params p;
  const LinearAnalysis la = linear_analysis(p);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(la.damped[i], la.undamped[i]);
    EXPECT_GT(la.damped[i], 0.97 * la.undamped[i]);
    EXPECT_GT(la.damping_ratio[i], 0.0);
  }
  p.c2 = 0.0;
  const LinearAnalysis l0 = linear_analysis(p);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(l0.damped[i], l0.undamped[i], 1e-9);
}

// Fact: on the falling branch (v < v_cr) the friction slope is negative; the paper's case is self-excited.
TEST(Analysis, SlidingStabilityFollowsFrictionSlope) {
  Params p;
  const LinearAnalysis la = linear_analysis(p);
  const double s = p.v / p.v_cr;
  EXPECT_NEAR(la.friction_slope, p.mu * p.m1 * p.g * (s * s - 1) / p.v_cr, 1e-9);
  EXPECT_GT(la.sliding_growth_rate[0], 0.0);
  p.v = 1.2 * p.v_cr;  // rising branch: positive slope damps the bit
  EXPECT_LT(linear_analysis(p).sliding_growth_rate[0], 0.0);
}
