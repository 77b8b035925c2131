// The samples of a run taken from each step's own dense-output evaluation (Options::own_dense_output, the default)
// against the same run sampled through the library's GetDky at every sample (own_dense_output = false): a
// cross-check over whole runs, every column of every sample, for each method and the formulations that change
// what the interpolant carries (energy states, variational states, regularised friction, a fixed step). The two
// must agree bit for bit; the largest relative difference is reported when they do not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "reference/problems.hpp"
#include "vibrodrill/integrator.hpp"

using namespace vibrodrill;
namespace ref = vibrodrill::reference;

namespace {

struct Scene {
  const char* name;
  bool impact;
  Method method;
  double t_end;
  void (*adjust)(Options&);
  std::size_t min_events = 10;  ///< regularised friction has no bit events
  double dt = 7e-4;             ///< sample interval [s]
};

void none(Options&) {}
void energy(Options& o) { o.energy = true; }
void variational(Options& o) { o.variational = true; }
void regularised(Options& o) { o.friction = Friction::Regularised, o.epsilon = 1e-3; }
void fixed_step(Options& o) { o.fixed_step = 2e-4; }
void loose(Options& o) { o.rtol = 1e-5, o.atol = 1e-7; }

// The largest |a - b| / max(|a|, |b|) over two columns (0 where both are 0), or infinity for unequal lengths.
template <class T>
double max_relative_difference(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return INFINITY;
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double x = static_cast<double>(a[i]), y = static_cast<double>(b[i]);
    const double scale = std::max(std::fabs(x), std::fabs(y));
    if (x != y) worst = std::max(worst, scale > 0 ? std::fabs(x - y) / scale : INFINITY);
  }
  return worst;
}

template <class T>
bool bitwise_equal(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

class OwnDenseOutput : public ::testing::TestWithParam<Scene> {};

TEST_P(OwnDenseOutput, SamplesAreTheLibrarysBitForBit) {
  const Scene& s = GetParam();
  const Params p = ref::paper(s.impact);
  Options own;
  own.method = s.method;
  s.adjust(own);
  Options library = own;
  library.own_dense_output = false;
  // A grid that is not a multiple of the steps (0.7 ms: samples fall anywhere inside them), or a sparse one (the
  // own evaluation pauses between samples and resumes).
  std::vector<double> t_eval;
  for (int k = 0; s.dt * k <= s.t_end; ++k) t_eval.push_back(s.dt * k);
  const Solution a = simulate(p, own, s.t_end, State{0, 0, 0, 0}, t_eval);
  const Solution b = simulate(p, library, s.t_end, State{0, 0, 0, 0}, t_eval);
  ASSERT_EQ(a.t.size(), t_eval.size());
  ASSERT_GE(a.events.size(), s.min_events) << "the scene must switch modes for the comparison to cover resets";
  const std::vector<std::pair<const char*, double>> columns = {
      {"t", max_relative_difference(a.t, b.t)},
      {"y", max_relative_difference(a.y, b.y)},
      {"x_abs", max_relative_difference(a.x_abs, b.x_abs)},
      {"friction", max_relative_difference(a.friction, b.friction)},
      {"contact_force", max_relative_difference(a.contact_force, b.contact_force)},
      {"bit_mode", max_relative_difference(a.bit_mode, b.bit_mode)},
      {"contact", max_relative_difference(a.contact, b.contact)},
      {"energy", max_relative_difference(a.energy, b.energy)},
  };
  for (const auto& [column, difference] : columns) EXPECT_LE(difference, 1e-12) << column;
  EXPECT_TRUE(bitwise_equal(a.y, b.y)) << "largest relative difference in y: " << columns[1].second;
  EXPECT_TRUE(bitwise_equal(a.energy, b.energy)) << "largest relative difference in energy: " << columns[7].second;
  // Sampling never changes the run itself: the same events, the same end, the same steps.
  EXPECT_TRUE(bitwise_equal(a.events.t, b.events.t));
  EXPECT_TRUE(bitwise_equal(a.events.state, b.events.state));
  EXPECT_EQ(std::memcmp(a.y_end.data(), b.y_end.data(), sizeof(a.y_end)), 0);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  // The right-hand sides the samples cost over the events-only run (the same steps): the library's quartic
  // (Dormand-Prince) evaluates its interior one on every call, once per sample; the own evaluation two a sampled
  // step (its end and its interior), about 3 samples apart on this grid. (With the 0.2-ms fixed step the samples
  // are sparser than the steps, and a sampled step also needs f at its start: 3 there against the library's 1.)
  if (s.method == Method::DormandPrince && own.fixed_step == 0 && s.dt < 1e-3) {
    const Solution events_only = simulate(p, own, s.t_end, State{0, 0, 0, 0}, {});
    ASSERT_EQ(events_only.stats.steps, a.stats.steps);
    const double own_cost = static_cast<double>(a.stats.rhs_evals - events_only.stats.rhs_evals);
    const double library_cost = static_cast<double>(b.stats.rhs_evals - events_only.stats.rhs_evals);
    EXPECT_GE(library_cost, 0.95 * static_cast<double>(a.t.size()));
    EXPECT_LE(own_cost, 0.8 * library_cost) << own_cost << " against " << library_cost;
  }
}

INSTANTIATE_TEST_SUITE_P(
    WholeRuns, OwnDenseOutput,
    ::testing::Values(Scene{"dopri5_no_impact", false, Method::DormandPrince, 35.0, none},
                      Scene{"dopri5_impact", true, Method::DormandPrince, 30.0, none},
                      Scene{"dopri5_impact_loose", true, Method::DormandPrince, 30.0, loose},
                      Scene{"dopri5_sparse", true, Method::DormandPrince, 30.0, none, 10, 7.1e-3},
                      Scene{"dopri5_energy", true, Method::DormandPrince, 30.0, energy},
                      Scene{"dopri5_variational", false, Method::DormandPrince, 35.0, variational},
                      Scene{"dopri5_regularised", true, Method::DormandPrince, 30.0, regularised, 2},
                      Scene{"dopri5_fixed_step", true, Method::DormandPrince, 30.0, fixed_step},
                      Scene{"verner_impact", true, Method::Verner, 30.0, none},
                      Scene{"fehlberg_impact", true, Method::Fehlberg, 30.0, none},
                      Scene{"bdf_impact", true, Method::Bdf, 30.0, none}),
    [](const ::testing::TestParamInfo<Scene>& info) { return std::string(info.param.name); });

}  // namespace
