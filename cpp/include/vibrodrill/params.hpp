#pragma once
/// Physical parameters of the percussive-rotary drill model (paper section 3.2, eqs 1-6), with their field table.
#include <array>
#include <tuple>

#include "vibrodrill/fields.hpp"
#include "vibrodrill/options.hpp"  // a scene and its solver options travel together

namespace vibrodrill {

/// How the impact-added friction of eq 4 enters the bit equation.
enum class AddedFriction : int {
  /// The blow raises the normal force to m1 g + I: kinetic friction mu (m1 g + I) shape(|x'|) opposes
  /// sliding and the static threshold becomes mu (m1 g + I). The physically consistent reading (default).
  NormalForce = 0,
  /// Eq 2 as printed: +Phi = +mu I is an applied force on the bit (it pushes the bit forward);
  /// friction keeps its normal force m1 g. Kept for comparison with the paper.
  Literal = 1,
};

/// Parameters with the paper's symbols, SI units; units, meanings and valid ranges: FieldTable<Params> below.
/// Defaults: the section 4.2.1 case and the contact of section 4.2.2; v_cr and gap are not given by the paper
/// and their defaults are documented modelling decisions (README).
struct Params {
  double m1 = 250.0;
  double m2 = 100.0;
  double k1 = 156250.0;
  double k2 = 35156.0;
  double c2 = 250.0;
  double v = 1.5;
  double mu = 0.4;
  double g = 9.81;
  double v_cr = 2.0;  // calibrated: README
  double gap = 0.03;  // calibrated: README
  double k0 = 9.0e6;
  double c0 = 0.1;
  bool impact = true;
  AddedFriction added_friction = AddedFriction::NormalForce;

  /// Throws std::invalid_argument naming the field, its value and the valid range.
  void validate() const;
  /// Static friction force f_st = mu m1 g [N] (eq 3).
  double static_friction() const { return mu * m1 * g; }
};

template <>
struct EnumTable<AddedFriction> {
  static constexpr const char* name = "AddedFriction";
  static constexpr std::array<Enumerator<AddedFriction>, 2> values{
      {{AddedFriction::NormalForce, "NormalForce"}, {AddedFriction::Literal, "Literal"}}};
};

template <>
struct FieldTable<Params> {
  static constexpr auto fields = std::make_tuple(
      field("m1", &Params::m1, "kg", "bit mass", positive),
      field("m2", &Params::m2, "kg", "striker mass", positive),
      field("k1", &Params::k1, "N/m", "main spring 3 stiffness", positive),
      field("k2", &Params::k2, "N/m", "secondary spring 6 stiffness", positive),
      field("c2", &Params::c2, "N s/m", "dashpot 8 viscous coefficient", nonnegative),
      field("v", &Params::v, "m/s", "drive speed", positive),
      field("mu", &Params::mu, "-", "coefficient of (static) dry friction (eqs 1, 3)", positive),
      field("g", &Params::g, "m/s^2", "gravity acceleration", positive),
      field("v_cr", &Params::v_cr, "m/s", "critical (Stribeck) velocity of eq 1", positive),
      field("gap", &Params::gap, "m", "gap Delta of eq 6 between striker and bit", nonnegative),
      field("k0", &Params::k0, "N/m", "contact stiffness of eq 6", positive),
      field("c0", &Params::c0, "N s/m", "contact damping of eq 6", nonnegative),
      field("impact", &Params::impact, "", "false: the no-impact system of eq 5 (no contact, no added friction)"),
      field("added_friction", &Params::added_friction, "", "reading of eq 4 (AddedFriction)"));
};

}  // namespace vibrodrill
