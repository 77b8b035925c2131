// The explicit pairs deliver their order: end-state errors of fixed steps on a smooth scene (no event), and the
// right-hand sides each step costs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reference/problems.hpp"
#include "vibrodrill/integrator.hpp"

using namespace vibrodrill;
namespace ref = vibrodrill::reference;

namespace {

// Frictionless and smooth (no bit modes, no contact): the fixed-step error is the method's alone, and without
// root functions the library evaluates no interpolant, so the right-hand sides are the steps' own.
Params smooth() {
  Params p = ref::paper(false);
  p.mu = 1e-12;
  return p;
}

const State kLaunch{0.01, -0.01, 0.0, 0.0};
constexpr double kSpan = 1.0;  // [s]

Solution fixed(Method m, double h) {
  Options o;
  o.method = m;
  o.fixed_step = h;
  o.friction = Friction::Regularised;  // no bit modes and no contact: no root functions, no dense output
  o.epsilon = 1e-3;                    // [m/s]; tanh(x2'/epsilon) x mu = 1e-12 is a smooth, negligible force
  return simulate(smooth(), o, kSpan, kLaunch, {});
}

double max_error(const Solution& s, const Solution& reference) {
  double e = 0;
  for (int i = 0; i < 4; ++i) e = std::max(e, std::fabs(s.y_end[i] - reference.y_end[i]));
  return e;
}

struct Pair {
  Method method;
  int order;        ///< the pair's propagated order
  int rhs_per_step; ///< new right-hand sides a step (a first-same-as-last pair reuses its last stage)
  double h0;        ///< [s] the largest of the three fixed steps, in the asymptotic range and above rounding
};

}  // namespace

// Fact: halving a fixed step divides the end-state error by 2^order (observed order within 0.5 of the pair's),
// and each step costs the pair's stages: Dormand-Prince 5(4) 6 new right-hand sides (7 stages, the last reused),
// Verner 6(5) 8 and Fehlberg 7(8) 13 (SUNDIALS 6.4's ERKStep would reuse their last stage although it is not
// the step's result: Verner would make 7 a step and converge at order 3).
TEST(Order, ExplicitPairsConvergeAtTheirOrder) {
  for (const Pair& pair : {Pair{Method::DormandPrince, 5, 6, 4e-3}, Pair{Method::Verner, 6, 8, 1e-2},
                           Pair{Method::Fehlberg, 8, 13, 2e-2}}) {
    const Solution reference = fixed(Method::Fehlberg, pair.h0 / 16);
    std::vector<double> err;
    std::vector<long> rhs, steps;
    for (double h : {pair.h0, pair.h0 / 2, pair.h0 / 4}) {
      const Solution s = fixed(pair.method, h);
      ASSERT_EQ(s.events.size(), 0u);
      err.push_back(max_error(s, reference));
      rhs.push_back(s.stats.rhs_evals), steps.push_back(s.stats.steps);
    }
    // Per step: the run's start-up evaluations cancel in the difference between two step sizes.
    for (std::size_t k = 1; k < rhs.size(); ++k)
      EXPECT_EQ(rhs[k] - rhs[k - 1], pair.rhs_per_step * (steps[k] - steps[k - 1]))
          << "method " << static_cast<int>(pair.method) << ": " << rhs[k - 1] << " evaluations in " << steps[k - 1]
          << " steps, " << rhs[k] << " in " << steps[k];
    for (std::size_t k = 1; k < err.size(); ++k) {
      const double observed = std::log2(err[k - 1] / err[k]);
      EXPECT_NEAR(observed, pair.order, 0.5)
          << "method " << static_cast<int>(pair.method) << " errors " << err[k - 1] << " -> " << err[k];
    }
  }
}
