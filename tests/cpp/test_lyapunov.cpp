// Benettin's QR bookkeeping (hybrid/lyapunov.hpp) and the Lyapunov trace of a run (Options::lyapunov_interval).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hybrid/lyapunov.hpp"
#include "reference/problems.hpp"
#include "reference/solution_helpers.hpp"
#include "vibrodrill/integrator.hpp"

using namespace vibrodrill;
namespace ref = vibrodrill::reference;
using RowMatrix = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;

namespace {

// A rotation (orthonormal, det 1) from a fixed seed, and an upper-triangular R with diagonal exp(a).
RowMatrix rotation() {
  RowMatrix A;
  A << 0.3, -1.2, 0.5, 2.0, 1.1, 0.4, -0.7, 0.2, -0.6, 0.9, 1.3, -0.1, 0.8, 0.05, -0.4, 1.7;
  RowMatrix Q = Eigen::HouseholderQR<RowMatrix>(A).householderQ();
  if (Q.determinant() < 0) Q.col(0) = -Q.col(0);
  return Q;
}

RowMatrix triangular(const std::array<double, 4>& a) {
  RowMatrix R = RowMatrix::Zero();
  for (int i = 0; i < 4; ++i) {
    R(i, i) = std::exp(a[i]);
    for (int j = i + 1; j < 4; ++j) R(i, j) = 0.3 * (i + 1) - 0.2 * j;
  }
  return R;
}

}  // namespace

// Fact (the QR bookkeeping): for Phi = Q0 R with R upper triangular, diag exp(a_i) > 0, one QR step gives back Q0
// (the unique QR with a positive diagonal), adds a_i to the log sums, and records the running exponents a_i / t.
// A second step over the identity frame adds nothing.
TEST(Lyapunov, QrStepRecoversTheTriangularFactor) {
  const std::array<double, 4> a{2.0, 0.5, -1.0, -3.0};
  const RowMatrix Q0 = rotation();
  RowMatrix phi = Q0 * triangular(a);
  Mode slide;
  slide.bit = BitMode::SlipForward;
  detail::Lyapunov lyap(0.5, slide, 1e-8, 1e-10);
  EXPECT_FALSE(lyap.update(0.25, slide, phi.data()));  // not due before one interval
  ASSERT_TRUE(lyap.update(0.5, slide, phi.data()));
  EXPECT_LT((phi - Q0).cwiseAbs().maxCoeff(), 1e-13);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(lyap.log_sums()[i], a[i], 1e-12) << i;
  EXPECT_FALSE(lyap.update(0.9, slide, phi.data()));
  phi = RowMatrix::Identity();
  ASSERT_TRUE(lyap.update(1.0, slide, phi.data()));
  EXPECT_LT((phi - RowMatrix::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  Solution s;
  std::copy(phi.data(), phi.data() + 16, s.phi_end.begin());
  lyap.finish(1.0, s);  // no new point at the time of the last QR step
  ASSERT_EQ(s.lyapunov_times.size(), 2u);
  ASSERT_EQ(s.lyapunov_trace.size(), 8u);
  EXPECT_DOUBLE_EQ(s.lyapunov_times[1], 1.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.lyapunov_trace[i], a[i] / 0.5, 1e-12);
    EXPECT_NEAR(s.lyapunov_trace[4 + i], a[i] / 1.0, 1e-12);
  }
}

// Fact (the stick rule): a switch into stick makes the fourth sum exactly -inf from then on, whatever R_44 is; a
// run that starts in stick does not (its x1' perturbations survive the stick).
TEST(Lyapunov, SwitchIntoStickCollapsesTheFourthDirection) {
  Mode stick, slide;
  stick.bit = BitMode::Stick;
  slide.bit = BitMode::SlipForward;
  RowMatrix phi = rotation();
  detail::Lyapunov from_stick(1.0, stick, 1e-8, 1e-10);
  EXPECT_FALSE(from_stick.update(0.5, slide, phi.data()));
  EXPECT_TRUE(from_stick.update(1.0, slide, phi.data()));
  EXPECT_FALSE(from_stick.collapsed());
  EXPECT_TRUE(std::isfinite(from_stick.log_sums()[3]));
  detail::Lyapunov lyap(1.0, slide, 1e-8, 1e-10);
  phi = rotation();
  EXPECT_FALSE(lyap.update(0.2, stick, phi.data()));
  EXPECT_FALSE(lyap.update(0.4, slide, phi.data()));
  EXPECT_TRUE(lyap.update(1.0, slide, phi.data()));
  EXPECT_TRUE(lyap.collapsed());
  EXPECT_EQ(lyap.log_sums()[3], -INFINITY);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(lyap.log_sums()[i], 0.0, 1e-14);
}

// Fact (Liouville): without events, log |det Phi| = integral of trace J = -(c2/m2) t for the linear system of eq 5
// (friction negligible, no impact), so the running exponents sum to -c2/m2 at every QR step; and for a linear
// system they tend to the real parts of the eigenvalues of its matrix, each pair twice.
TEST(Lyapunov, LinearSystemSumsToTheTraceAndTendsToTheRealParts) {
  Params p = ref::paper(false);
  p.mu = 1e-12;  // the bit never stops (u > 0), friction below the tolerance
  Options o;
  o.rtol = 1e-10, o.atol = 1e-12;
  o.variational = true;
  o.lyapunov_interval = 0.05;
  const double t_end = 200.0;
  const Solution s = simulate(p, o, t_end, State{0.01, -0.01, 0.0, 0.0}, {});
  ASSERT_EQ(s.events.size(), 0u);
  const std::size_t n = s.lyapunov_times.size();
  ASSERT_GT(n, 1000u);
  EXPECT_DOUBLE_EQ(s.lyapunov_times.back(), t_end);
  double worst = 0;
  for (std::size_t k = 0; k < n; ++k) {
    double sum = 0;
    for (int i = 0; i < 4; ++i) sum += s.lyapunov_trace[4 * k + i];
    worst = std::max(worst, std::fabs(sum + p.c2 / p.m2));
  }
  EXPECT_LT(worst, 1e-7 * p.c2 / p.m2);
  Eigen::Matrix4d S = Eigen::Matrix4d::Zero();
  S(0, 2) = S(1, 3) = 1.0;
  S(2, 0) = -(p.k1 + p.k2) / p.m1, S(2, 1) = p.k2 / p.m1;
  S(3, 0) = p.k2 / p.m2, S(3, 1) = -p.k2 / p.m2, S(3, 3) = -p.c2 / p.m2;
  std::array<double, 4> re, got;
  const Eigen::Vector4cd lambda = S.eigenvalues();
  for (int i = 0; i < 4; ++i) re[i] = lambda[i].real(), got[i] = s.lyapunov_trace[4 * (n - 1) + i];
  std::sort(re.rbegin(), re.rend());
  std::sort(got.rbegin(), got.rend());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], re[i], 0.02 * std::fabs(re[3])) << i;
}

// Fact: the Coulomb block sticks, so from its first stick the fourth exponent is -inf; nothing is NaN, the trace
// times increase, and the partial trace of a stopped run is the complete run's up to where it stopped.
TEST(Lyapunov, StickingRunReportsMinusInfinityAndNoNaN) {
  const auto c = ref::coulomb_block();
  Options o;
  o.variational = true;
  o.lyapunov_interval = 0.01;
  const Solution s = simulate(c.p, o, 3.0, c.y0, {});
  const auto sticks = ref::events_of(s, EventKind::Stick);
  ASSERT_GE(sticks.size(), 1u);
  for (std::size_t k = 0; k < s.lyapunov_times.size(); ++k) {
    if (k > 0) {
      EXPECT_GT(s.lyapunov_times[k], s.lyapunov_times[k - 1]);
    }
    for (int i = 0; i < 4; ++i) EXPECT_FALSE(std::isnan(s.lyapunov_trace[4 * k + i]));
    const bool after_stick = s.lyapunov_times[k] >= sticks[0];
    EXPECT_EQ(std::isinf(s.lyapunov_trace[4 * k + 3]), after_stick) << s.lyapunov_times[k];
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(s.lyapunov_trace[4 * k + i]));
  }
  Options budget = o;
  budget.max_steps = static_cast<long>(s.stats.steps / 2);
  try {
    simulate(c.p, budget, 3.0, c.y0, {});
    FAIL() << "the step budget must stop the run";
  } catch (const RunStopped& e) {
    ASSERT_TRUE(e.partial());
    const Solution& part = *e.partial();
    ASSERT_GT(part.lyapunov_times.size(), 1u);
    EXPECT_DOUBLE_EQ(part.lyapunov_times.back(), part.t_end);
    for (std::size_t k = 0; k + 1 < part.lyapunov_times.size(); ++k) {
      EXPECT_DOUBLE_EQ(part.lyapunov_times[k], s.lyapunov_times[k]);
      EXPECT_DOUBLE_EQ(part.lyapunov_trace[4 * k], s.lyapunov_trace[4 * k]);
    }
  }
}

// Fact: the option is checked with the rest (a QR step needs the variational equations).
TEST(Lyapunov, IntervalNeedsVariational) {
  Options o;
  o.lyapunov_interval = 0.1;
  try {
    o.validate();
    FAIL() << "lyapunov_interval without variational must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lyapunov_interval = 0.1"), std::string::npos) << e.what();
  }
  o.variational = true;
  EXPECT_NO_THROW(o.validate());
  o.lyapunov_interval = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}
