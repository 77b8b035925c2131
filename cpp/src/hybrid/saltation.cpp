#include "hybrid/saltation.hpp"

#include <algorithm>
#include <cmath>

namespace vibrodrill::detail {

// S = R + (f+ - R f-) grad(g)^T / (grad(g) . f-), with g the guard that fired and R the Jacobian of the reset
// (sticking fixes x1' = -v, so it zeroes that row). Guards are affine in the state, so their gradient by central
// differences is exact to rounding.
void apply_saltation(const CallbackContext& ctx, const double* y_before, const Mode& before, Guard guard, double* y,
                     Stats& stats) {
  const Model& model = ctx.model;
  const int i_guard = slot(guard);
  double fm[4], fp[4], grad[4], g[kGuards], dg[kGuards];
  model.rhs(y_before, before, fm);
  model.rhs(y, ctx.mode, fp);
  for (int j = 0; j < 4; ++j) {
    double yp[4] = {y_before[0], y_before[1], y_before[2], y_before[3]}, ym[4];
    std::copy(yp, yp + 4, ym);
    const double h = 1e-6 * std::max(1.0, std::fabs(y_before[j]));
    yp[j] += h, ym[j] -= h;
    model.guards(yp, fm, before, g, dg);
    const double gp = g[i_guard];
    model.guards(ym, fm, before, g, dg);
    grad[j] = (gp - g[i_guard]) / (2 * h);
  }
  double R[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  if (ctx.mode.bit == BitMode::Stick && before.bit != BitMode::Stick) R[10] = 0.0;  // x1' := -v
  double rate = 0.0, Rfm[4];
  for (int i = 0; i < 4; ++i) rate += grad[i] * fm[i];
  multiply4<1>(R, fm, Rfm);
  double S[16];
  const bool tangent = !(std::fabs(rate) > 1e-12 * (std::fabs(grad[0] * fm[0]) + std::fabs(grad[1] * fm[1]) +
                                                   std::fabs(grad[2] * fm[2]) + std::fabs(grad[3] * fm[3]) + 1e-300));
  if (tangent) ++stats.grazing_saltations;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) S[i * 4 + j] = R[i * 4 + j] + (tangent ? 0.0 : (fp[i] - Rfm[i]) * grad[j] / rate);
  double* P = y + ctx.phi0;
  double out[16];
  multiply4<4>(S, P, out);
  std::copy(out, out + 16, P);
}

}  // namespace vibrodrill::detail
