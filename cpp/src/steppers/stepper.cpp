#include "steppers/stepper.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "vibrodrill/errors.hpp"

namespace vibrodrill::detail {

void Stepper::attach(void* mem, const char* create_call) {
  if (!mem)
    throw SolverError(std::string(create_call) + " failed", cfg_.t0, cfg_.mode ? mode_name(*cfg_.mode) : "",
                      create_call, "");
  mem_ = mem;
  call(api_.set_err_handler, cfg_.err, cfg_.user_data);
}

void Stepper::configure() {
  const Options& o = *cfg_.options;
  call(api_.set_user_data, cfg_.user_data);
  call(api_.sv_tolerances, o.rtol, cfg_.atol);
  if (o.max_step > 0) call(api_.set_max_step, o.max_step);
  call(api_.set_max_num_steps, -1L);  // the run's own budget applies instead
  call(api_.set_stop_time, cfg_.t_stop);
  if (cfg_.nroot > 0) {
    call(api_.root_init, cfg_.nroot, cfg_.root);
    std::vector<int> dirs(static_cast<std::size_t>(cfg_.nroot), -1);  // every guard is left falling through 0
    call(api_.set_root_direction, dirs.data());
    call(api_.set_no_inactive_root_warn);  // a guard sitting on 0 after a reset
  }
}

StepOutcome Stepper::step(double tout, N_Vector y, double* tret) {
  sunrealtype t = *tret;
  if (cfg_.message) cfg_.message->clear();  // to tell which check refused
  const int flag = api_.evolve.fn(mem_, tout, y, &t, api_.one_step);
  if (is_close_roots(flag)) {
    close_roots_flag_ = flag, close_roots_call_ = api_.evolve.name;
    return StepOutcome::CloseRoots;
  }
  check(flag, api_.evolve.name);
  *tret = t;
  const StepOutcome outcome = flag == api_.root_return    ? StepOutcome::Root
                              : flag == api_.tstop_return ? StepOutcome::StopTime
                                                          : StepOutcome::Step;
  on_step(outcome, y, t);
  return outcome;
}

void Stepper::root_info(int* found) { call(api_.get_root_info, found); }

void Stepper::dky(double t, N_Vector out) { call(api_.get_dky, t, 0, out); }

void Stepper::reinit(double t, N_Vector y, Stats& totals, double h_safe) {
  add_counters(totals);
  restart(t, y, h_safe);
  call(api_.set_stop_time, cfg_.t_stop);
}

void Stepper::add_counters(Stats& s) {
  s.steps += query(api_.get_num_steps.fn);
  s.rhs_evals += query(api_.get_num_rhs_evals.fn);
  if (cfg_.nroot > 0) s.root_evals += query(api_.get_num_g_evals.fn);
  s.error_test_failures += query(api_.get_num_err_test_fails.fn);
  add_own_counters(s);
}

long Stepper::steps() { return query(api_.get_num_steps.fn); }

double Stepper::current_time() { return query(api_.get_current_time.fn); }

double Stepper::last_step() { return query(api_.get_last_step.fn); }

void Stepper::check(int flag, const char* call) {
  if (cfg_.pending && *cfg_.pending) std::rethrow_exception(*cfg_.pending);
  if (flag >= 0) return;
  const std::string name = flag_name(flag);
  const double t = error_time();
  const std::string mode = cfg_.mode ? mode_name(*cfg_.mode) : "";
  std::ostringstream os;
  os.precision(10);
  os << call << " failed with " << name << " at t = " << t << " s in mode " << mode;
  if (cfg_.message && !cfg_.message->empty()) os << ": " << *cfg_.message;
  throw SolverError(os.str(), t, mode, call, name);
}

bool Stepper::is_close_roots(int flag) const {
  if (flag != api_.ill_input || (cfg_.pending && *cfg_.pending) || !cfg_.message) return false;
  const std::string& m = *cfg_.message;
  // CVODE reports it from cvRcheck2; ARKODE from arkRootCheck2 or, on the call after a root return, from
  // arkStopTests ("Root found at and very near t = ...").
  return m.rfind("cvRcheck2", 0) == 0 || m.rfind("arkRootCheck2", 0) == 0 ||
         m.rfind("arkStopTests: Root found at and very near", 0) == 0;
}

void Stepper::fail_close_roots() {
  check(close_roots_flag_, close_roots_call_);
  throw SolverError("close roots", error_time(), cfg_.mode ? mode_name(*cfg_.mode) : "", close_roots_call_, "");
}

std::string Stepper::flag_name(int flag) const {
  char* name = api_.get_return_flag_name(flag);
  std::string s = name ? name : "unknown";
  std::free(name);
  return s;
}

double Stepper::error_time() {
  const double t = mem_ ? current_time() : cfg_.t0;
  if (std::isfinite(t)) return t;
  return cfg_.t_settled ? *cfg_.t_settled : cfg_.t0;
}

std::unique_ptr<Stepper> make_stepper(const StepperConfig& c) {
  return is_explicit(c.options->method) ? make_erk_stepper(c) : make_cvode_stepper(c);
}

}  // namespace vibrodrill::detail
