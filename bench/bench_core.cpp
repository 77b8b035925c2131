// C++ benchmarks of the core: a 10-s run of the paper's case from a state on its attractor, with and without
// impact, at rtol 1e-8 (the benchmark), for every method and formulation, plus the cost of one right-hand
// side and one guard evaluation, so that the integrator's overhead over pure right-hand-side work can be read off.
#include <benchmark/benchmark.h>

#include <vector>

#include "reference/problems.hpp"
#include "vibrodrill/integrator.hpp"

using namespace vibrodrill;
namespace ref = vibrodrill::reference;

namespace {

// A state on the attractor: 40 s from the paper's launch (the build-up takes ~25 s).
const State& attractor(bool impact) {
  static const State with = simulate(ref::paper(true), Options(), 40.0, State{0, 0, 0, 0}, {}).y_end;
  static const State without = simulate(ref::paper(false), Options(), 40.0, State{0, 0, 0, 0}, {}).y_end;
  return impact ? with : without;
}

void paper_run_with(benchmark::State& state, bool impact, Options o, bool dense) {
  const Params p = ref::paper(impact);
  const State y0 = attractor(impact);
  std::vector<double> t_eval;
  if (dense)
    for (int i = 0; i <= 10000; ++i) t_eval.push_back(1e-3 * i);
  Stats last;
  for (auto _ : state) {
    Solution s = simulate(p, o, 10.0, y0, t_eval);
    benchmark::DoNotOptimize(s.y_end);
    last = s.stats;
  }
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["events"] = static_cast<double>(last.events);
  state.counters["rhs_evals"] = static_cast<double>(last.rhs_evals);
  state.counters["root_evals"] = static_cast<double>(last.root_evals);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(last.steps), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["events_per_s"] =
      benchmark::Counter(static_cast<double>(last.events), benchmark::Counter::kIsIterationInvariantRate);
}

void paper_run(benchmark::State& state, bool impact, Method method, double rtol, bool dense) {
  Options o;
  o.method = method;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  paper_run_with(state, impact, o, dense);
}

void BM_PaperImpact_Bdf(benchmark::State& s) { paper_run(s, true, Method::Bdf, 1e-8, false); }
// "No more model than the scene needs": the no-impact scene run with impact on but a gap of 10 m that the striker
// never reaches, i.e. with the contact guards and their companions evaluated for nothing. Against
// BM_PaperNoImpact_* (impact off, no contact guards) this is their cost.
void unreachable_gap_run(benchmark::State& state, Method m) {
  Params p = ref::paper(true);
  p.gap = 10.0;
  Options o;
  o.method = m, o.rtol = 1e-8, o.atol = 1e-10;
  const State y0 = attractor(false);
  long events = 0;
  for (auto _ : state) {
    Solution s = simulate(p, o, 10.0, y0, {});
    benchmark::DoNotOptimize(s.y_end);
    events = s.stats.events;
  }
  state.counters["events"] = static_cast<double>(events);
}
void BM_PaperNoImpact_Bdf_UnreachableGapGuards(benchmark::State& s) { unreachable_gap_run(s, Method::Bdf); }
void BM_PaperNoImpact_Dopri5_UnreachableGapGuards(benchmark::State& s) {
  unreachable_gap_run(s, Method::DormandPrince);
}
void BM_PaperNoImpact_Bdf(benchmark::State& s) { paper_run(s, false, Method::Bdf, 1e-8, false); }
void BM_PaperImpact_Adams(benchmark::State& s) { paper_run(s, true, Method::Adams, 1e-8, false); }
void BM_PaperNoImpact_Adams(benchmark::State& s) { paper_run(s, false, Method::Adams, 1e-8, false); }
// The explicit pairs and the alternative formulations on the same 10-s scenes (rtol 1e-8 unless fixed-step).
void BM_PaperImpact_Dopri5(benchmark::State& s) { paper_run(s, true, Method::DormandPrince, 1e-8, false); }
void BM_PaperNoImpact_Dopri5(benchmark::State& s) { paper_run(s, false, Method::DormandPrince, 1e-8, false); }
void BM_PaperImpact_Verner(benchmark::State& s) { paper_run(s, true, Method::Verner, 1e-8, false); }
void BM_PaperNoImpact_Verner(benchmark::State& s) { paper_run(s, false, Method::Verner, 1e-8, false); }
void BM_PaperImpact_Fehlberg(benchmark::State& s) { paper_run(s, true, Method::Fehlberg, 1e-8, false); }
void BM_PaperNoImpact_Fehlberg(benchmark::State& s) { paper_run(s, false, Method::Fehlberg, 1e-8, false); }
Options alternative(Method m, Friction f, double eps, EventLocation where, double h) {
  Options o;
  o.method = m, o.friction = f, o.epsilon = eps, o.event_location = where, o.fixed_step = h;
  return o;
}
void BM_PaperNoImpact_RegularisedBdf_eps1e4(benchmark::State& s) {
  paper_run_with(s, false, alternative(Method::Bdf, Friction::Regularised, 1e-4, EventLocation::Roots, 0), false);
}
void BM_PaperNoImpact_RegularisedDopri5_eps1e4(benchmark::State& s) {
  paper_run_with(s, false, alternative(Method::DormandPrince, Friction::Regularised, 1e-4, EventLocation::Roots, 0),
                 false);
}
void BM_PaperNoImpact_SignFixedStep_h1e4(benchmark::State& s) {
  paper_run_with(s, false, alternative(Method::DormandPrince, Friction::Sign, 0, EventLocation::Roots, 1e-4), false);
}
void BM_PaperNoImpact_StepEndDopri5(benchmark::State& s) {
  paper_run_with(s, false, alternative(Method::DormandPrince, Friction::Switched, 0, EventLocation::StepEnd, 0),
                 false);
}
// 1-ms samples (10 001 over the 10 s) against the events-only runs above: the cost of the samples.
void BM_PaperImpact_Bdf_Sampled1ms(benchmark::State& s) { paper_run(s, true, Method::Bdf, 1e-8, true); }
void BM_PaperNoImpact_Bdf_Sampled1ms(benchmark::State& s) { paper_run(s, false, Method::Bdf, 1e-8, true); }
void BM_PaperImpact_Dopri5_Sampled1ms(benchmark::State& s) { paper_run(s, true, Method::DormandPrince, 1e-8, true); }
void BM_PaperNoImpact_Dopri5_Sampled1ms(benchmark::State& s) {
  paper_run(s, false, Method::DormandPrince, 1e-8, true);
}
void BM_PaperImpact_Bdf_NoGrazingGuards(benchmark::State& s) {
  const Params p = ref::paper(true);
  Options o;
  o.detect_grazing = false;
  for (auto _ : s) benchmark::DoNotOptimize(simulate(p, o, 10.0, attractor(true), {}).y_end);
}

// One right-hand-side and one guard evaluation (the integrator's hottest code).
void BM_Rhs(benchmark::State& s) {
  const Model m(ref::paper(true));
  double y[4] = {0.01, 0.026, 0.3, 0.5}, f[4];
  const Mode mode{BitMode::SlipForward, ContactMode::Touching};
  for (auto _ : s) {
    m.rhs(y, mode, f);
    benchmark::DoNotOptimize(f);
    benchmark::ClobberMemory();
  }
}
void BM_Guards(benchmark::State& s) {
  const Model m(ref::paper(true));
  double y[4] = {0.01, 0.026, 0.3, 0.5}, f[4], g[4], dg[4];
  const Mode mode{BitMode::SlipForward, ContactMode::Touching};
  for (auto _ : s) {
    m.rhs(y, mode, f);
    m.guards(y, f, mode, g, dg);
    benchmark::DoNotOptimize(g);
    benchmark::DoNotOptimize(dg);
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK(BM_PaperImpact_Bdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_Bdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperImpact_Adams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_Adams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperImpact_Dopri5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_Dopri5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperImpact_Verner)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_Verner)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperImpact_Fehlberg)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_Fehlberg)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_RegularisedBdf_eps1e4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_RegularisedDopri5_eps1e4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_SignFixedStep_h1e4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_StepEndDopri5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperImpact_Bdf_Sampled1ms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_Bdf_Sampled1ms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperImpact_Dopri5_Sampled1ms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_Dopri5_Sampled1ms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperImpact_Bdf_NoGrazingGuards)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_Bdf_UnreachableGapGuards)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperNoImpact_Dopri5_UnreachableGapGuards)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rhs);
BENCHMARK(BM_Guards);
BENCHMARK_MAIN();
