#include "hybrid/callbacks.hpp"

#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <exception>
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

int rhs_callback(sunrealtype, N_Vector yv, N_Vector ydotv, void* context) {
  return guarded(context, [&](CallbackContext& c) {
    const double* y = NV_DATA_S(yv);
    double* dy = NV_DATA_S(ydotv);
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(y[i])) return 1;  // recoverable: the library retries with a smaller step
    c.model.rhs(y, c.mode, dy);
    if (c.opt.energy) c.model.power(y, c.mode, dy + 4);
    if (c.phi0 >= 0) {  // variational equations: Phi' = J(y) Phi in the current mode
      double J[16];
      c.model.jacobian(y, c.mode, J);
      multiply4<4>(J, y + c.phi0, dy + c.phi0);
    }
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(dy[i])) return 1;  // overflow: never hand the library a NaN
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

void error_callback(int, const char*, const char* function, char* message, void* context) {
  auto* c = static_cast<CallbackContext*>(context);
  try {
    c->sundials_message = std::string(function) + ": " + message;
  } catch (...) {
  }
}

}  // namespace vibrodrill::detail
