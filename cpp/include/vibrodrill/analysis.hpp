#pragma once
/// Linear eigen-analysis of the no-impact system (eq 5), with Eigen.
#include <array>

#include "vibrodrill/params.hpp"

namespace vibrodrill {

struct LinearAnalysis {
  double omega1;                       ///< partial frequency of bit on spring 3, sqrt(k1/m1) [rad/s]
  double omega2;                       ///< partial frequency of striker on spring 6, sqrt(k2/m2) [rad/s]
  double ratio;                        ///< omega2 / omega1 (the paper's rule wants 0.75-0.8)
  double omega_bit_partial;            ///< sqrt((k1 + k2) / m1), the conclusion's cycle frequency [rad/s]
  std::array<double, 2> undamped;      ///< normal frequencies of eq 5 without friction and c2, descending [rad/s]
  std::array<double, 2> damped;        ///< |Im| of the eigenvalues with c2, descending [rad/s]
  std::array<double, 2> damping_ratio; ///< -Re/|lambda| of those eigenvalues (c2 only)
  /// Real parts of the eigenvalues linearised about steady sliding with the drive (u = v), including the
  /// friction slope of eq 1; a positive one means the steady sliding is self-excited [1/s].
  std::array<double, 2> sliding_growth_rate;
  std::array<double, 2> sliding_frequency;  ///< |Im| of those eigenvalues [rad/s]
  double friction_slope;               ///< dF/du at u = v [N s/m] (negative on the falling branch)
};

/// Throws std::invalid_argument for invalid parameters.
LinearAnalysis linear_analysis(const Params& p);

}  // namespace vibrodrill
