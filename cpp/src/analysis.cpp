#include "vibrodrill/analysis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace vibrodrill {
namespace {

// Eigenvalues of the first-order form of M q'' + C q' + K q = 0, sorted by descending |Im|, one of each pair.
void modal(const Eigen::Matrix2d& M, const Eigen::Matrix2d& C, const Eigen::Matrix2d& K, std::array<double, 2>& freq,
           std::array<double, 2>& re) {
  Eigen::Matrix4d S = Eigen::Matrix4d::Zero();
  const Eigen::Matrix2d Minv = M.inverse();
  S.topRightCorner<2, 2>() = Eigen::Matrix2d::Identity();
  S.bottomLeftCorner<2, 2>() = -Minv * K;
  S.bottomRightCorner<2, 2>() = -Minv * C;
  Eigen::EigenSolver<Eigen::Matrix4d> es(S, false);
  std::vector<std::complex<double>> ev;
  for (int i = 0; i < 4; ++i)
    if (es.eigenvalues()[i].imag() >= 0.0) ev.push_back(es.eigenvalues()[i]);
  // Overdamped pairs give two real roots: keep the two least-damped.
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) {
    return a.imag() != b.imag() ? a.imag() > b.imag() : a.real() > b.real();
  });
  for (int i = 0; i < 2; ++i) {
    freq[i] = i < static_cast<int>(ev.size()) ? ev[i].imag() : 0.0;
    re[i] = i < static_cast<int>(ev.size()) ? ev[i].real() : 0.0;
  }
}

}  // namespace

LinearAnalysis linear_analysis(const Params& p) {
  p.validate();
  LinearAnalysis a{};
  a.omega1 = std::sqrt(p.k1 / p.m1);
  a.omega2 = std::sqrt(p.k2 / p.m2);
  a.ratio = a.omega2 / a.omega1;
  a.omega_bit_partial = std::sqrt((p.k1 + p.k2) / p.m1);
  Eigen::Matrix2d M, K, C;
  M << p.m1, 0, 0, p.m2;
  K << p.k1 + p.k2, -p.k2, -p.k2, p.k2;
  // Undamped: generalized symmetric problem K phi = w^2 M phi.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> ges(K, M);
  a.undamped = {std::sqrt(ges.eigenvalues()[1]), std::sqrt(ges.eigenvalues()[0])};
  C << 0, 0, 0, p.c2;
  std::array<double, 2> re{};
  modal(M, C, K, a.damped, re);
  for (int i = 0; i < 2; ++i) {
    const double mag = std::hypot(re[i], a.damped[i]);
    a.damping_ratio[i] = mag > 0 ? -re[i] / mag : 0.0;
  }
  // Steady sliding at u = v: friction f_st shape(u) has slope f_st shape'(v), acting as a bit damper.
  const double s = p.v / p.v_cr;
  a.friction_slope = p.static_friction() * (-1.0 / p.v_cr + s * s / p.v_cr);
  Eigen::Matrix2d Cs;
  Cs << a.friction_slope, 0, 0, p.c2;
  modal(M, Cs, K, a.sliding_frequency, a.sliding_growth_rate);
  return a;
}

}  // namespace vibrodrill
