#include "hybrid/callbacks.hpp"

#include <arkode/arkode.h>
#include <cvode/cvode.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <exception>
#include <sstream>
#include <string>

#include "hybrid/context.hpp"
#include "hybrid/saltation.hpp"

namespace vibrodrill::detail {
namespace {

// Run a callback's body on its context: whatever it throws is stashed there and reported to the library as -1.
template <class Body>
int guarded(void* context, Body body) {
  auto* c = static_cast<CallbackContext*>(context);
  try {
    return body(*c);
  } catch (...) {
    c->pending = std::current_exception();
    return -1;
  }
}

}  // namespace

// The callbacks read the serial vectors' data directly (NV_DATA_S): the generic N_VGetArrayPointer is a dispatch
// through the unoptimised library.

int rhs_callback(sunrealtype t, N_Vector yv, N_Vector ydotv, void* context) {
  return guarded(context, [&](CallbackContext& c) {
    const double* y = NV_DATA_S(yv);
    double* dy = NV_DATA_S(ydotv);
    // A non-finite value is noted (for the message should the library give up) and refused as recoverable: the
    // library retries with a smaller step.
    auto refuse = [&](int i, bool derivative, double value) {
      c.non_finite = {t, i, derivative, value};
      return 1;
    };
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(y[i])) return refuse(i, false, y[i]);
    c.model.rhs(y, c.mode, dy);
    if (c.opt.energy) c.model.power(y, c.mode, dy + 4);
    if (c.phi0 >= 0) {  // variational equations: Phi' = J(y) Phi in the current mode
      double J[16];
      c.model.jacobian(y, c.mode, J);
      multiply4<4>(J, y + c.phi0, dy + c.phi0);
    }
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(dy[i])) return refuse(i, true, dy[i]);  // overflow: never hand the library a NaN
    return 0;
  });
}

int jacobian_callback(sunrealtype, N_Vector yv, N_Vector, SUNMatrix J, void* context, N_Vector, N_Vector, N_Vector) {
  return guarded(context, [&](CallbackContext& c) {
    double a[16];
    c.model.jacobian(NV_DATA_S(yv), c.mode, a);
    SUNMatZero(J);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) SM_ELEMENT_D(J, i, j) = a[i * 4 + j];
    // Energy rows are left zero: those states never feed back into the dynamics, so Newton still converges.
    // Variational block: d(J Phi)/dPhi is J on each column of Phi; the second-derivative terms d(J Phi)/dy are
    // left out (an inexact Newton matrix, which only slows convergence).
    if (c.phi0 >= 0)
      for (int col = 0; col < 4; ++col)
        for (int i = 0; i < 4; ++i)
          for (int k = 0; k < 4; ++k) SM_ELEMENT_D(J, c.phi0 + i * 4 + col, c.phi0 + k * 4 + col) = a[i * 4 + k];
    return 0;
  });
}

// Every root function is "exit when falling through zero": a primary guard, or the negated derivative of one,
// whose falling zero is a minimum of that guard.
int root_callback(sunrealtype, N_Vector yv, sunrealtype* gout, void* context) {
  return guarded(context, [&](CallbackContext& c) {
    double g[kGuards], dg[kGuards];
    c.eval_guards(NV_DATA_S(yv), g, dg);
    for (int k = 0; k < c.num_primary; ++k) gout[k] = g[slot(c.primary[k])];
    if (c.has_companions())
      for (int k = 0; k < c.num_primary; ++k) {
        const int i = slot(c.primary[k]);
        gout[c.num_primary + k] = dg[i] == 0.0 && g[i] == 1.0 ? 1.0 : -dg[i];  // an inactive slot stays inactive
      }
    return 0;
  });
}

namespace {

// The library's wording for a right-hand side that kept overflowing ("failed in a recoverable manner, but no
// recovery is possible", or a Newton iteration that diverged), in words a user can act on. The codes are the same
// numbers in CVODE and ARKODE.
bool is_rhs_failure(int code) {
  static_assert(CV_RHSFUNC_FAIL == ARK_RHSFUNC_FAIL && CV_UNREC_RHSFUNC_ERR == ARK_UNREC_RHSFUNC_ERR &&
                    CV_REPTD_RHSFUNC_ERR == ARK_REPTD_RHSFUNC_ERR && CV_FIRST_RHSFUNC_ERR == ARK_FIRST_RHSFUNC_ERR &&
                    CV_CONV_FAILURE == ARK_CONV_FAILURE,
                "CVODE and ARKODE share their return codes");
  return code == CV_RHSFUNC_FAIL || code == CV_UNREC_RHSFUNC_ERR || code == CV_REPTD_RHSFUNC_ERR ||
         code == CV_FIRST_RHSFUNC_ERR || code == CV_CONV_FAILURE;
}

std::string non_finite_text(const CallbackContext& c) {
  static const char* const state[] = {"x1", "x2", "x1'", "x2'"};
  static const char* const derivative[] = {"x1'", "x2'", "x1''", "x2''"};
  const auto& n = c.non_finite;
  std::ostringstream os;
  os.precision(10);
  os << "the " << (n.derivative ? "derivative of the state" : "state") << " became non-finite ("
     << (n.derivative ? derivative : state)[n.component] << " = " << n.value << " at t = " << n.t
     << " s): the scene is unstable, or too stiff for this method at these tolerances"
     << (c.opt.method == Method::Bdf ? " (try a smaller max_step)" : " (a non-stiff method: try method = 'bdf')");
  return os.str();
}

}  // namespace

void error_callback(int code, const char*, const char* function, char* message, void* context) {
  auto* c = static_cast<CallbackContext*>(context);
  try {
    c->sundials_message = std::string(function) + ": " + message;
    if (is_rhs_failure(code) && c->non_finite.component >= 0)
      c->sundials_message = non_finite_text(*c) + " [" + c->sundials_message + "]";
  } catch (...) {
  }
}

}  // namespace vibrodrill::detail
