#include "hybrid/lyapunov.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <algorithm>
#include <limits>

namespace vibrodrill::detail {

Lyapunov::Lyapunov(double interval, const Mode& initial, double rtol, double atol)
    : interval_(interval), min_scale_(smallest_scale(rtol, atol)), next_(interval), last_bit_(initial.bit) {}

double Lyapunov::smallest_scale(double rtol, double atol) {
  // rtol + atol / s <= kShrinkPrecisionLoss (rtol + atol): about atol / (9 rtol) where rtol dominates, and
  // 1 / kShrinkPrecisionLoss where atol does (the frame then shrinks by that factor at most between QR steps).
  return atol / (kShrinkPrecisionLoss * (rtol + atol) - rtol);
}

bool Lyapunov::update(double t, const Mode& m, double* phi) {
  // A run that starts in stick keeps x1' perturbations through it (J's x1' row is zero, Phi's stays as it was):
  // only a switch into stick, whose saltation zeroes that row, collapses a direction.
  if (m.bit == BitMode::Stick && last_bit_ != BitMode::Stick) collapsed_ = true;
  last_bit_ = m.bit;
  // The stretch test is a 4x4 QR (about 470 ns, a tenth of a variational step): every kStretchCheck-th point
  // only, which a stretch of 1e8 cannot outrun by the 1e8 more that would lose the smaller exponents; a shrink is
  // caught within the same kStretchCheck points of passing smallest_scale.
  if (t < next_ && (++points_ % kStretchCheck != 0 || !too_stretched(phi))) return false;
  orthonormalise(t, phi);
  // The next due time from t, not from next_: a step longer than the interval does not queue QR steps.
  next_ = t + interval_;
  return true;
}

bool Lyapunov::too_stretched(const double* phi) const {
  using Matrix = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;
  const Eigen::Map<const Matrix> P(phi);
  const Eigen::HouseholderQR<Matrix> qr(P);
  const Matrix& R = qr.matrixQR();
  // After a collapse the fourth direction is rounding residue by construction: it is -inf whatever R_44 says.
  const int n = collapsed_ ? 3 : 4;
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (int i = 0; i < n; ++i) lo = std::min(lo, std::fabs(R(i, i))), hi = std::max(hi, std::fabs(R(i, i)));
  return !(hi <= kMaxStretch && lo >= hi / kMaxStretch && lo >= min_scale_);
}

void Lyapunov::orthonormalise(double t, double* phi) {
  using Matrix = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;
  Eigen::Map<Matrix> P(phi);
  const Eigen::HouseholderQR<Matrix> qr(P);
  Matrix Q = qr.householderQ();
  const Matrix& R = qr.matrixQR();
  for (int i = 0; i < 4; ++i) {
    const double r = R(i, i);
    if (r < 0.0) Q.col(i) = -Q.col(i);  // R_ii > 0: the frame turns continuously from one QR step to the next
    sums_[static_cast<std::size_t>(i)] += std::log(std::fabs(r));  // -inf for an exactly zero R_ii, never NaN
  }
  if (collapsed_) sums_[3] = -std::numeric_limits<double>::infinity();
  P = Q;
  times_.push_back(t);
  for (double s : sums_) trace_.push_back(t > 0.0 ? s / t : 0.0);
}

void Lyapunov::finish(double t, Solution& s) {
  // The last QR step at t_end itself, written back: phi_end is then the orthonormal frame at t_end (as at every
  // QR step), not the matrix grown since the step before.
  if (t > 0.0 && (times_.empty() || t > times_.back())) orthonormalise(t, s.phi_end.data());
  s.lyapunov_times = std::move(times_);
  s.lyapunov_trace = std::move(trace_);
}

}  // namespace vibrodrill::detail
