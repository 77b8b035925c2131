// The enumeration tables of the result codes and the field table of the counters, and the decisions a Solution
// records: what the bindings and the Python layer read instead of listing or re-deriving them.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "reference/problems.hpp"
#include "vibrodrill/integrator.hpp"

using namespace vibrodrill;
namespace ref = vibrodrill::reference;

namespace {

// The names of EnumTable<E>, in the table's order.
template <class E>
std::vector<std::string> names_of() {
  std::vector<std::string> out;
  for (const auto& v : EnumTable<E>::values) out.emplace_back(v.name);
  return out;
}

}  // namespace

// Fact: the result codes' tables are dense (a code indexes the names) and carry the names the event log and the
// messages use, so the bindings' tuples EVENT_KINDS, BIT_MODES and STOP_REASONS are the codes' names.
TEST(Tables, ResultCodesAreNamedByDenseTables) {
  static_assert(enum_is_dense<EventKind>() && enum_is_dense<BitMode>() && enum_is_dense<StopReason>());
  EXPECT_EQ(names_of<EventKind>(), (std::vector<std::string>{"stick", "slip", "reversal", "contact_on", "contact_off"}));
  EXPECT_EQ(names_of<BitMode>(), (std::vector<std::string>{"stick", "slip_forward", "slip_backward"}));
  EXPECT_EQ(names_of<StopReason>(),
            (std::vector<std::string>{"reached_t_end", "interrupted", "budget", "zeno", "solver_failure"}));
  for (const auto& v : EnumTable<EventKind>::values) EXPECT_STREQ(event_kind_name(v.value), v.name);
  for (const auto& v : EnumTable<BitMode>::values) EXPECT_STREQ(bit_mode_name(v.value), v.name);
  EXPECT_EQ(mode_name(Mode{BitMode::SlipBackward, ContactMode::Touching}), "slip_backward/touching");
  // A code outside the table (cast from an int) has no label: named by its number, or "unknown".
  EXPECT_EQ(enum_label(static_cast<EventKind>(9)), nullptr);
  EXPECT_EQ(enum_name(static_cast<BitMode>(7)), "7");
  EXPECT_STREQ(bit_mode_name(static_cast<BitMode>(-1)), "unknown");
}

// Fact: each early stop names its reason, the one its partial Solution records and the bindings map to a type.
TEST(Tables, EachEarlyStopNamesItsReason) {
  EXPECT_EQ(Interrupted("i", 0.0, "").reason(), StopReason::Interrupted);
  EXPECT_EQ(BudgetError("b", 0.0, "").reason(), StopReason::Budget);
  EXPECT_EQ(ZenoError("z", 0.0, "").reason(), StopReason::Zeno);
  EXPECT_EQ(SolverError("s", 0.0, "", "CVode", "CV_TOO_MUCH_WORK").reason(), StopReason::SolverFailure);
}

// Fact: the counters' table lists every member of Stats once, in declaration order with distinct names, counts for
// the longs and seconds for the times; what it reads from a run is the run's counters.
TEST(Tables, StatsTableCoversEveryCounter) {
  const std::vector<FieldInfo> rows = field_infos<Stats>();
  int counts = 0, reals = 0;
  std::set<std::string> names;
  for (const FieldInfo& f : rows) {
    names.insert(f.name);
    if (f.kind == FieldKind::Count) {
      ++counts;
      EXPECT_STREQ(f.unit, "") << f.name;
    } else if (f.kind == FieldKind::Real) {
      ++reals;
      EXPECT_STREQ(f.unit, "s") << f.name;
    }
  }
  EXPECT_EQ(names.size(), rows.size());
  EXPECT_EQ(sizeof(Stats), counts * sizeof(long) + reals * sizeof(double));  // no member left out of the table
  EXPECT_EQ(counts + reals, static_cast<int>(rows.size()));
  EXPECT_STREQ(rows.front().name, "steps");
  EXPECT_STREQ(rows.back().name, "time_touching");

  const Solution s = simulate(ref::paper(true), Options(), 0.3, State{0, 0, 0, 0}, {});
  double time_in_bit_modes = 0.0;
  long steps = -1, events = -1;
  for_each_field<Stats>([&](const auto& row) {
    const std::string name = row.info.name;
    if (name == "steps") steps = static_cast<long>(s.stats.*(row.member));
    if (name == "events") events = static_cast<long>(s.stats.*(row.member));
    if (name.rfind("time_s", 0) == 0) time_in_bit_modes += static_cast<double>(s.stats.*(row.member));
  });
  EXPECT_EQ(steps, s.stats.steps);
  EXPECT_EQ(events, static_cast<long>(s.events.size()));
  EXPECT_NEAR(time_in_bit_modes, 0.3, 1e-12);  // stick + forward + backward slip cover the run
}

// Fact: a Solution records the decisions the run took. Events are re-stepped only by the explicit pairs with
// reintegrate_events (CVODE's BDF and Adams keep their interpolant); grazing is tracked only where guards are
// located (roots, with switched friction, or regularised friction with contact guards).
TEST(Tables, SolutionRecordsTheDecisionsItTook) {
  const Params impact = ref::paper(true), smooth = ref::paper(false);
  auto run = [](const Params& p, const Options& o) { return simulate(p, o, 0.05, State{0, 0, 0, 0}, {}); };
  for (const auto& m : EnumTable<Method>::values)
    for (bool asked : {true, false}) {
      Options o;
      o.method = m.value;
      o.reintegrate_events = asked;
      const Solution s = run(impact, o);
      EXPECT_EQ(s.reintegrate_events, asked && is_explicit(m.value)) << m.name << " " << asked;
      EXPECT_TRUE(s.detect_grazing) << m.name;
      EXPECT_EQ(s.stop_reason, StopReason::ReachedEnd);
      EXPECT_TRUE(s.complete);
    }
  Options off;
  off.detect_grazing = false;
  EXPECT_FALSE(run(impact, off).detect_grazing);
  Options step_end;
  step_end.event_location = EventLocation::StepEnd;
  step_end.method = Method::DormandPrince;
  EXPECT_FALSE(run(impact, step_end).detect_grazing);
  Options regularised;
  regularised.friction = Friction::Regularised;
  regularised.epsilon = 1e-3;
  EXPECT_TRUE(run(impact, regularised).detect_grazing);  // the contact guards remain
  EXPECT_FALSE(run(smooth, regularised).detect_grazing);  // no guard at all
  Options sign;
  sign.friction = Friction::Sign;
  sign.method = Method::DormandPrince;
  sign.fixed_step = 1e-4;
  EXPECT_FALSE(run(impact, sign).detect_grazing);
}

// Fact: an early stop's partial Solution records the reason of the stop that ended it.
TEST(Tables, PartialSolutionsRecordTheirStopReason) {
  Options budget;
  budget.max_steps = 300;
  try {
    simulate(ref::paper(true), budget, 10.0, State{0, 0, 0, 0}, {});
    FAIL() << "expected BudgetError";
  } catch (const BudgetError& e) {
    ASSERT_TRUE(e.partial());
    EXPECT_EQ(e.partial()->stop_reason, StopReason::Budget);
    EXPECT_FALSE(e.partial()->complete);
  }
  try {
    simulate(ref::paper(true), Options(), 10.0, State{0, 0, 0, 0}, {}, [] { return true; });
    FAIL() << "expected Interrupted";
  } catch (const Interrupted& e) {
    ASSERT_TRUE(e.partial());
    EXPECT_EQ(e.partial()->stop_reason, StopReason::Interrupted);
  }
  Options zeno;
  zeno.zeno_dt = 10.0;
  zeno.zeno_events = 4;
  auto c = ref::coulomb_block();
  c.p.v_cr = 0.5;
  try {
    simulate(c.p, zeno, 10.0, c.y0, {});
    FAIL() << "expected ZenoError";
  } catch (const ZenoError& e) {
    ASSERT_TRUE(e.partial());
    EXPECT_EQ(e.partial()->stop_reason, StopReason::Zeno);
  }
  Options dopri;
  dopri.method = Method::DormandPrince;
  try {
    simulate(ref::paper(true), dopri, 1.0, State{1e306, 0, 0, 0}, {});
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    ASSERT_TRUE(e.partial());
    EXPECT_EQ(e.partial()->stop_reason, StopReason::SolverFailure);
  }
}
