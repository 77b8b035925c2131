#pragma once
// Lyapunov exponents by Benettin's re-orthonormalisation (Options::lyapunov_interval): the state-transition matrix
// Phi of the hybrid flow (variational equations with the saltation at every event) is replaced by the Q of its
// QR factorisation every interval of model time, and log R_ii accumulated. Private header.
#include <array>
#include <vector>

#include "vibrodrill/model.hpp"
#include "vibrodrill/solution.hpp"

namespace vibrodrill::detail {

/// The running Lyapunov spectrum of one run, from t = 0.
///
/// A slip -> stick switch fixes x1' = -v, so its saltation matrix zeroes that row and Phi has rank 3 from then on
/// (nothing in the smooth flow or a later saltation restores the lost direction). The fourth exponent is then
/// exactly -inf, decided from the mode sequence (not from the size of R_44, which after the collapse is rounding
/// residue); the other three are those of the rank-3 product, carried by the first three columns of Q, which the
/// triangular factorisation keeps independent of the fourth.
class Lyapunov {
 public:
  /// Re-orthonormalise every `interval` [s] of model time (> 0), starting from the mode at t = 0, with Phi
  /// integrated at the tolerances rtol, atol (Options; they set the smallest scale the frame may shrink to).
  Lyapunov(double interval, const Mode& initial, double rtol, double atol);

  /// After each settled point t, in mode m after any switch there, with the 4x4 row-major Phi at phi: note a
  /// stick that began, and replace Phi by Q when an interval has passed, or sooner when Phi has stretched or shrunk
  /// too far (too_stretched, tested every kStretchCheck points). True when Phi changed (the integrator must restart
  /// there).
  bool update(double t, const Mode& m, double* phi);

  /// The largest stretch of Phi's frame between QR steps: a diagonal of its R beyond kMaxStretch, or two that far
  /// apart. Benettin's sums are additive, so a QR step sooner changes nothing but rounding; waiting longer does:
  /// past it the columns of Phi turn parallel to within rounding (the smaller exponents are lost) and then
  /// overflow (interval = 1e300 over 300 s of the paper's case gave NaN exponents, over 800 s a SolverError).
  static constexpr double kMaxStretch = 1e8;
  /// The stretch is tested at every kStretchCheck-th settled point.
  static constexpr long kStretchCheck = 8;
  /// How far the frame may shrink before the tolerances stop resolving it: Phi's entries of size s are integrated
  /// to rtol s + atol, a relative precision rtol + atol / s, and the frame is kept where that stays within
  /// kShrinkPrecisionLoss times the unit frame's rtol + atol. Below it a uniformly contracting frame (every
  /// exponent negative, a stable equilibrium) is integrated to no accuracy: interval = 1e300 gave exponents 0.9
  /// 1/s off those of the Jacobian's eigenvalues, and different ones at every atol.
  static double smallest_scale(double rtol, double atol);
  static constexpr double kShrinkPrecisionLoss = 10.0;
  /// True when Phi (row-major 4x4) has stretched beyond kMaxStretch since the last QR step, or shrunk below
  /// smallest_scale (the fourth direction left out once it has collapsed).
  bool too_stretched(const double* phi) const;

  /// One QR step at t: Phi (row-major 4x4) becomes Q (with R_ii > 0), log R_ii is accumulated, and the running
  /// exponents at t join the trace.
  void orthonormalise(double t, double* phi);

  /// Move the trace into s, with a last point at t from s.phi_end (the end of the run or of its partial part).
  void finish(double t, Solution& s);

  /// The sums of log R_ii so far; index 3 is -inf once a stick has collapsed a direction.
  const std::array<double, 4>& log_sums() const { return sums_; }
  bool collapsed() const { return collapsed_; }

 private:
  double interval_;
  double min_scale_;  // smallest_scale(rtol, atol)
  double next_;
  BitMode last_bit_;
  bool collapsed_ = false;
  long points_ = 0;  // settled points seen, for kStretchCheck
  std::array<double, 4> sums_{};
  std::vector<double> times_, trace_;
};

}  // namespace vibrodrill::detail
