// The explicit pairs keep their order through events: the state at a located event comes from a real step of the
// method (Options::reintegrate_events), so on fixed steps the event time and the event state converge at the
// pair's order, against the Coulomb block's analytic stick (tests/reference/problems.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "reference/problems.hpp"
#include "vibrodrill/integrator.hpp"

using namespace vibrodrill;
namespace ref = vibrodrill::reference;

namespace {

struct StickError {
  double time;   ///< |t_event - t_stop| [s]
  double state;  ///< |x1(t_event) - x1_exact(t_stop)| [m] (the bit position at the stick)
};

// The first event of the block from the paper's launch on a fixed step h, against the analytic stop: slip at
// x1 = (Fs/k1)(cos(w t) - 1) until u = x1' + v reaches 0 at t_stop.
StickError first_stick(Method m, double h, bool reintegrate) {
  auto c = ref::coulomb_block();
  // Closer to the analytic block than the shared problem needs elsewhere: there the Stribeck term of eq 1 (u /
  // v_cr = 1e-10) and the striker spring put a floor of 7e-12 s under the stop time, above Fehlberg's error.
  c.p.v_cr = 1e30, c.p.k2 = 1e-20;
  Options o;
  o.method = m;
  o.fixed_step = h;
  o.reintegrate_events = reintegrate;
  const double t_end = c.t_stop + 0.5 * c.t_stick;  // the stick, not yet the slip after it
  const Solution s = simulate(c.p, o, t_end, c.y0, {});
  EXPECT_GE(s.events.size(), 1u);
  if (s.events.size() < 1) return {NAN, NAN};
  EXPECT_EQ(s.events.kind[0], static_cast<std::int8_t>(EventKind::Stick));
  const double fs = c.p.mu * c.p.m1 * c.p.g;
  const double x1_exact = (fs / c.p.k1) * (std::cos(c.omega * c.t_stop) - 1.0);
  return {std::fabs(s.events.t[0] - c.t_stop), std::fabs(s.events.state[0] - x1_exact)};
}

struct Pair {
  Method method;
  int order;
  std::array<int, 3> whole;  ///< the fixed steps: t_stop / (m + 1/2), so the stop always falls mid-step
};

std::array<double, 3> steps(const Pair& pair) {
  const double t_stop = ref::coulomb_block().t_stop;
  std::array<double, 3> h{};
  for (std::size_t k = 0; k < 3; ++k) h[k] = t_stop / (pair.whole[k] + 0.5);
  return h;
}

// Observed orders between successive steps: log(e_k-1 / e_k) / log(h_k-1 / h_k).
std::vector<double> orders(const std::array<double, 3>& h, const std::vector<double>& err) {
  std::vector<double> out;
  for (std::size_t k = 1; k < err.size(); ++k) out.push_back(std::log(err[k - 1] / err[k]) / std::log(h[k - 1] / h[k]));
  return out;
}

// Steps where each pair's errors lie in its asymptotic range (Dormand-Prince's time error approaches order 5 from
// below: 2.8, 3.5, 4.1 ... 4.8 from m = 1 to 16) and above rounding (Fehlberg reaches 4e-17 s at m = 6).
const Pair kPairs[] = {{Method::DormandPrince, 5, {6, 12, 16}},
                       {Method::Verner, 6, {1, 2, 4}},
                       {Method::Fehlberg, 8, {1, 2, 3}}};

}  // namespace

// Fact: with the event state from a real step, the event time of the first stick converges at the pair's order
// (observed within 0.6 of it) and the event state at least at that order (Verner's and Fehlberg's come out
// 0.5-0.9 above it), as each pair does on a smooth scene (test_order.cpp). The stick is where the relative velocity
// u reaches zero: the refined time is the root of the discrete flow, so its error is the method's, not the
// interpolant's (which gives order 5 in time for every pair: measured 4.9-5.1).
TEST(EventReintegration, StickTimeAndStateConvergeAtThePairsOrder) {
  for (const Pair& pair : kPairs) {
    const auto h = steps(pair);
    std::vector<double> et, ex;
    for (double hk : h) {
      const StickError e = first_stick(pair.method, hk, true);
      et.push_back(e.time), ex.push_back(e.state);
    }
    for (const double q : orders(h, et))
      EXPECT_NEAR(q, pair.order, 0.6) << "method " << static_cast<int>(pair.method) << " time errors " << et[0]
                                      << ", " << et[1] << ", " << et[2];
    for (const double q : orders(h, ex))
      EXPECT_GT(q, pair.order - 0.6) << "method " << static_cast<int>(pair.method) << " state errors " << ex[0]
                                      << ", " << ex[1] << ", " << ex[2];
  }
}

// Fact (the cross-check that the re-integration is what delivers the order): from the dense output, Fehlberg
// 7(8)'s event state converges only at the order of ARKODE's degree-5 Hermite interpolant, at least 1.5 below 8,
// and is less accurate than the re-integrated one at every step.
TEST(EventReintegration, DenseOutputEventStatesCapFehlbergsOrder) {
  const Pair& pair = kPairs[2];
  const auto h = steps(pair);
  std::vector<double> on, off;
  for (double hk : h) {
    on.push_back(first_stick(pair.method, hk, true).state);
    off.push_back(first_stick(pair.method, hk, false).state);
  }
  for (const double q : orders(h, off)) EXPECT_LT(q, pair.order - 1.5) << off[0] << ", " << off[1] << ", " << off[2];
  for (std::size_t k = 0; k < on.size(); ++k) EXPECT_LT(on[k], off[k]);
}

// Fact: CVODE keeps its own interpolant (of its method's order), so the switch changes nothing there: BDF and Adams
// give bitwise the same run with it on and off.
TEST(EventReintegration, CvodeMethodsAreUnchanged) {
  const auto c = ref::coulomb_block();
  const double t_end = c.t_stop + 2.5 * c.t_stick;  // a stick, a slip, and on
  for (Method m : {Method::Bdf, Method::Adams}) {
    Options on, off;
    on.method = off.method = m;
    off.reintegrate_events = false;
    const Solution a = simulate(c.p, on, t_end, c.y0, {});
    const Solution b = simulate(c.p, off, t_end, c.y0, {});
    ASSERT_GE(a.events.size(), 2u);
    ASSERT_EQ(a.events.size(), b.events.size());
    for (std::size_t k = 0; k < a.events.size(); ++k) EXPECT_EQ(a.events.t[k], b.events.t[k]);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(a.y_end[i], b.y_end[i]);
    EXPECT_EQ(a.stats.rhs_evals, b.stats.rhs_evals);
  }
}

// Fact: on the paper's stick-slip cycle the re-integrated final state converges with the tolerance where the
// dense output's stalls: 10 s from a state on the limit cycle (94 stick and slip events), at rtol 1e-11 each pair
// ends within 1e-9 of Fehlberg 7(8) at rtol 1e-14 (measured: 5e-12, 4e-11, 2e-10 for Dormand-Prince, Verner,
// Fehlberg), with the reference's event sequence; from the dense output Fehlberg ends 2.5e-6 off.
TEST(EventReintegration, FinalStateConvergesThroughManyEvents) {
  const Params p = ref::paper(false);
  Options bdf;
  const State y0 = simulate(p, bdf, 40.0, State{0, 0, 0, 0}, {}).y_end;  // on the limit cycle
  auto run = [&](Method m, double rtol, bool reintegrate) {
    Options o;
    o.method = m, o.rtol = rtol, o.atol = 1e-2 * rtol, o.reintegrate_events = reintegrate;
    return simulate(p, o, 10.0, y0, {});
  };
  const Solution reference = run(Method::Fehlberg, 1e-14, true);
  ASSERT_GT(reference.events.size(), 80u);
  auto error = [&](const Solution& s) {
    double e = 0;
    for (int i = 0; i < 4; ++i) e = std::max(e, std::fabs(s.y_end[i] - reference.y_end[i]));
    return e;
  };
  for (Method m : {Method::DormandPrince, Method::Verner, Method::Fehlberg}) {
    const Solution s = run(m, 1e-11, true);
    EXPECT_EQ(s.events.kind, reference.events.kind) << "method " << static_cast<int>(m);
    EXPECT_LT(error(s), 1e-9) << "method " << static_cast<int>(m);
  }
  EXPECT_GT(error(run(Method::Fehlberg, 1e-11, false)), 1e-7);
}
