// The model's forces, vector fields and Jacobian: eqs 1-6 at chosen states.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "vibrodrill/model.hpp"

using namespace vibrodrill;

TEST(Params, DefaultsAreThePaperCase) {
  Params p;
  EXPECT_DOUBLE_EQ(std::sqrt(p.k1 / p.m1), 25.0);            // omega1 of section 4.2.1
  EXPECT_NEAR(std::sqrt(p.k2 / p.m2), 18.75, 1e-4);           // omega2
  EXPECT_DOUBLE_EQ(p.m2 / p.m1, 0.4);                         // beta
  EXPECT_NO_THROW(p.validate());
}

TEST(Params, ValidationNamesFieldValueAndRange) {
  auto message = [](Params p) {
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Params p;
  p.m1 = -1.0;
  EXPECT_NE(message(p).find("m1 = -1"), std::string::npos);
  EXPECT_NE(message(p).find("> 0"), std::string::npos);
  p = Params();
  p.c2 = -0.5;
  EXPECT_NE(message(p).find("c2"), std::string::npos);
  p = Params();
  p.v_cr = std::nan("");
  EXPECT_NE(message(p).find("v_cr"), std::string::npos);
  p = Params();
  p.c2 = 0.0;  // zero damping is valid
  EXPECT_EQ(message(p), "");
}

TEST(Model, FrictionFollowsEq1InSlip) {
  Params p;
  Model m(p);
  const double fst = p.mu * p.m1 * p.g;
  for (double u : {0.1, 0.7, 1.5, 2.0, 3.5}) {
    const double y[4] = {0.0, 0.0, u - p.v, 0.0};
    const double expect = fst * (1 - u / p.v_cr + u * u * u / (3 * p.v_cr * p.v_cr * p.v_cr));
    EXPECT_NEAR(m.forces(y, Mode{BitMode::SlipForward, ContactMode::Free}).friction, expect, 1e-12 * fst);
    const double yb[4] = {0.0, 0.0, -u - p.v, 0.0};
    EXPECT_NEAR(m.forces(yb, Mode{BitMode::SlipBackward, ContactMode::Free}).friction, -expect, 1e-12 * fst);
  }
  // F(v_cr) = f_st / 3: the minimum of the characteristic (Figure 3)
  const double y[4] = {0.0, 0.0, p.v_cr - p.v, 0.0};
  EXPECT_NEAR(m.forces(y, Mode{BitMode::SlipForward, ContactMode::Free}).friction, fst / 3, 1e-12 * fst);
}

TEST(Model, StickFrictionBalancesAppliedForceAndBitDoesNotAccelerate) {
  Params p;
  Model m(p);
  const double y[4] = {-0.002, 0.001, -p.v, 0.3};
  const Mode stick{BitMode::Stick, ContactMode::Free};
  const Forces f = m.forces(y, stick);
  EXPECT_DOUBLE_EQ(f.applied, -p.k1 * y[0] - p.k2 * (y[0] - y[1]));
  EXPECT_DOUBLE_EQ(f.friction, f.applied);
  double dy[4];
  m.rhs(y, stick, dy);
  EXPECT_EQ(dy[2], 0.0);
  EXPECT_EQ(dy[0], -p.v);  // the bit stays put in absolute terms
}

TEST(Model, ContactForceEq6AndAddedFrictionReadings) {
  Params p;
  p.gap = 0.01;
  const double y[4] = {0.0, 0.0101, 0.1, 0.5};  // 0.1 mm inside the contact, moving in
  const double I = p.k0 * 1e-4 + p.c0 * 0.5;
  const Mode touch{BitMode::SlipForward, ContactMode::Touching};
  {
    Model m(p);  // normal-force reading: threshold mu (m1 g + I)
    const Forces f = m.forces(y, touch);
    EXPECT_NEAR(f.contact, I, 1e-9 * I);
    EXPECT_NEAR(f.threshold, p.mu * (p.m1 * p.g + I), 1e-9 * I);
    EXPECT_NEAR(f.applied, p.k2 * y[1], 1e-9);
  }
  {
    p.added_friction = AddedFriction::Literal;  // eq 2 as printed: +Phi = +mu I on the bit
    Model m(p);
    const Forces f = m.forces(y, touch);
    EXPECT_NEAR(f.threshold, p.mu * p.m1 * p.g, 1e-12);
    EXPECT_NEAR(f.applied, p.k2 * y[1] + p.mu * I, 1e-6);
  }
  Model m(p);
  EXPECT_EQ(m.forces(y, Mode{BitMode::SlipForward, ContactMode::Free}).contact, 0.0);
}

// The analytic Jacobian against central differences of the vector field, in every mode.
TEST(Model, JacobianMatchesFiniteDifferences) {
  for (auto reading : {AddedFriction::NormalForce, AddedFriction::Literal}) {
    Params p;
    p.gap = 0.01;
    p.added_friction = reading;
    Model m(p);
    const double y0[4] = {0.003, 0.0102, 0.4, 0.7};
    for (auto bit : {BitMode::Stick, BitMode::SlipForward, BitMode::SlipBackward})
      for (auto contact : {ContactMode::Free, ContactMode::Touching}) {
        const Mode mode{bit, contact};
        double y[4] = {y0[0], y0[1], bit == BitMode::SlipBackward ? -2.0 : y0[2], y0[3]};
        double J[16];
        m.jacobian(y, mode, J);
        for (int j = 0; j < 4; ++j) {
          double yp[4], ym[4], fp[4], fm[4];
          const double h = 1e-7 * std::max(1.0, std::fabs(y[j]));
          for (int k = 0; k < 4; ++k) yp[k] = ym[k] = y[k];
          yp[j] += h, ym[j] -= h;
          m.rhs(yp, mode, fp);
          m.rhs(ym, mode, fm);
          for (int i = 0; i < 4; ++i) {
            const double fd = (fp[i] - fm[i]) / (2 * h);
            EXPECT_NEAR(J[i * 4 + j], fd, 1e-5 * std::max(1.0, std::fabs(fd)))
                << "mode " << mode_name(mode) << " entry " << i << "," << j;
          }
        }
      }
  }
}

// Guard derivatives are the time derivatives of the guards along the flow (checked by a small Euler step).
TEST(Model, GuardDerivativesAreTimeDerivatives) {
  Params p;
  p.gap = 0.01;
  Model m(p);
  for (auto bit : {BitMode::Stick, BitMode::SlipForward, BitMode::SlipBackward})
    for (auto contact : {ContactMode::Free, ContactMode::Touching}) {
      const Mode mode{bit, contact};
      double y[4] = {0.003, 0.0102, bit == BitMode::Stick ? -p.v : 0.4, 0.7};
      double f[4], g[4], dg[4];
      m.rhs(y, mode, f);
      m.guards(y, f, mode, g, dg);
      const double h = 1e-7;
      double yp[4], ym[4], fp[4], fm[4], gp[4], gm[4], d[4];
      for (int k = 0; k < 4; ++k) yp[k] = y[k] + h * f[k], ym[k] = y[k] - h * f[k];
      m.rhs(yp, mode, fp), m.rhs(ym, mode, fm);
      m.guards(yp, fp, mode, gp, d), m.guards(ym, fm, mode, gm, d);
      for (int i = 0; i < 4; ++i) {
        const double fd = (gp[i] - gm[i]) / (2 * h);
        EXPECT_NEAR(dg[i], fd, 1e-5 * std::max(1.0, std::fabs(fd))) << mode_name(mode) << " guard " << i;
      }
    }
}
