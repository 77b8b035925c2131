#pragma once
// The state-transition matrix Phi of the hybrid flow (Options::variational): its product rule, used by the
// variational equations Phi' = J Phi between events, and its jump at an event (the saltation matrix). Private
// header.
#include "hybrid/context.hpp"
#include "vibrodrill/solution.hpp"

namespace vibrodrill::detail {

/// out = A B for a row-major 4x4 A and a row-major 4 x Cols B (Cols = 4: a matrix, 1: a vector), each entry
/// summed left to right. out must not alias B.
template <int Cols>
inline void multiply4(const double* A, const double* B, double* out) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < Cols; ++j)
      out[i * Cols + j] = A[i * 4] * B[j] + A[i * 4 + 1] * B[Cols + j] + A[i * 4 + 2] * B[2 * Cols + j] +
                          A[i * 4 + 3] * B[3 * Cols + j];
}

/// Apply the saltation matrix of the switch just made across `guard` (y_before in mode `before` -> y in the
/// context's mode) to the state-transition matrix at y + ctx.phi0. Counts a tangential switch, whose saltation is
/// undefined and not applied, in stats.grazing_saltations.
void apply_saltation(const CallbackContext& ctx, const double* y_before, const Mode& before, Guard guard, double* y,
                     Stats& stats);

}  // namespace vibrodrill::detail
