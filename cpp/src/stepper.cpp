#include "stepper.hpp"

#include <sstream>

#include "vibrodrill/errors.hpp"

namespace vibrodrill::detail {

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

bool Stepper::is_close_roots(int flag, int ill_input) const {
  if (flag != ill_input || (cfg_.pending && *cfg_.pending) || !cfg_.message) return false;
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

}  // namespace vibrodrill::detail
