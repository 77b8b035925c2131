#pragma once
/// Linear eigen-analysis of the no-impact system (eq 5), with Eigen.
#include <array>
#include <tuple>

#include "vibrodrill/fields.hpp"
#include "vibrodrill/params.hpp"

namespace vibrodrill {

/// Units and meanings of the fields: FieldTable<LinearAnalysis> below.
struct LinearAnalysis {
  double omega1;
  double omega2;
  double ratio;
  double omega_bit_partial;
  std::array<double, 2> undamped;
  std::array<double, 2> damped;
  std::array<double, 2> damping_ratio;
  std::array<double, 2> sliding_growth_rate;
  std::array<double, 2> sliding_frequency;
  double friction_slope;
};

template <>
struct FieldTable<LinearAnalysis> {
  using L = LinearAnalysis;
  static constexpr auto fields = std::make_tuple(
      field("omega1", &L::omega1, "rad/s", "partial frequency of the bit on spring 3, sqrt(k1/m1)"),
      field("omega2", &L::omega2, "rad/s", "partial frequency of the striker on spring 6, sqrt(k2/m2)"),
      field("ratio", &L::ratio, "-", "omega2 / omega1 (the paper's rule wants 0.75-0.8)"),
      field("omega_bit_partial", &L::omega_bit_partial, "rad/s",
            "sqrt((k1 + k2) / m1), the conclusion's cycle frequency"),
      field("undamped", &L::undamped, "rad/s", "normal frequencies of eq 5 without friction and c2, descending"),
      field("damped", &L::damped, "rad/s", "|Im| of the eigenvalues with c2, descending"),
      field("damping_ratio", &L::damping_ratio, "-", "-Re/|lambda| of those eigenvalues (c2 only)"),
      field("sliding_growth_rate", &L::sliding_growth_rate, "1/s",
            "real parts of the eigenvalues linearised about steady sliding with the drive (u = v), including the "
            "friction slope of eq 1; a positive one means the steady sliding is self-excited"),
      field("sliding_frequency", &L::sliding_frequency, "rad/s", "|Im| of those eigenvalues"),
      field("friction_slope", &L::friction_slope, "N s/m", "dF/du at u = v (negative on the falling branch)"));
};

/// Throws std::invalid_argument for invalid parameters.
LinearAnalysis linear_analysis(const Params& p);

}  // namespace vibrodrill
