"""Model parameters (paper section 3.2, eqs 1-6) as a frozen dataclass."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Literal

from . import _core

AddedFrictionName = Literal["normal_force", "literal"]
_ADDED_FRICTION = {
    "normal_force": _core.AddedFriction.NormalForce,
    "literal": _core.AddedFriction.Literal,
}
_FLOAT_FIELDS = ("m1", "m2", "k1", "k2", "c2", "v", "mu", "g", "v_cr", "gap", "k0", "c0")


@dataclass(frozen=True)
class Params:
    """Parameters of the percussive-rotary drill, SI units, with the paper's symbols.

    Defaults are the case of the paper's section 4.2.1 (``m1 = 250 kg``, ``m2 = 100 kg``,
    ``k1 = 156250 N/m``, ``k2 = 35156 N/m``, ``c2 = 250 N s/m``, ``v = 1.5 m/s``, ``mu = 0.4``) and the
    contact of section 4.2.2 (``k0 = 9e6 N/m``, ``c0 = 0.1 N s/m``). The paper gives neither ``v_cr`` nor
    ``gap``: their defaults are documented modelling decisions (README, "Modelling decisions").

    Parameters
    ----------
    m1 : float
        Bit mass [kg] (> 0).
    m2 : float
        Striker mass [kg] (> 0).
    k1 : float
        Main spring 3 stiffness [N/m] (> 0).
    k2 : float
        Secondary spring 6 stiffness [N/m] (> 0).
    c2 : float
        Dashpot 8 coefficient [N s/m] (>= 0).
    v : float
        Drive speed [m/s] (> 0).
    mu : float
        Coefficient of dry friction [-] (> 0), eq 1.
    g : float
        Gravity acceleration [m/s^2] (> 0).
    v_cr : float
        Critical (Stribeck) velocity of eq 1 [m/s] (> 0); the friction falls until ``|x'| = v_cr``.
    gap : float
        Gap Delta of eq 6 [m] (>= 0): contact when the striker coordinate ``x2 >= gap``.
    k0 : float
        Contact stiffness of eq 6 [N/m] (> 0).
    c0 : float
        Contact damping of eq 6 [N s/m] (>= 0).
    impact : bool
        ``False`` gives the no-impact system of eq 5 (no contact guards are evaluated at all).
    added_friction : {"normal_force", "literal"}
        Reading of eq 4. ``"normal_force"`` (default): the blow adds ``I`` to the normal force, so the
        kinetic friction is ``mu (m1 g + I) shape(|x'|)`` and the static threshold ``mu (m1 g + I)``.
        ``"literal"``: eq 2 as printed, ``+Phi = +mu I`` is a force pushing the bit forward.
    """

    m1: float = 250.0
    m2: float = 100.0
    k1: float = 156250.0
    k2: float = 35156.0
    c2: float = 250.0
    v: float = 1.5
    mu: float = 0.4
    g: float = 9.81
    v_cr: float = 2.0
    gap: float = 0.03
    k0: float = 9.0e6
    c0: float = 0.1
    impact: bool = True
    added_friction: AddedFrictionName = "normal_force"

    def __post_init__(self) -> None:
        for name in _FLOAT_FIELDS:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"{name} = {value!r} is out of range: must be a real number")
            object.__setattr__(self, name, float(value))
        if not isinstance(self.impact, bool):
            raise ValueError(f"impact = {self.impact!r} is out of range: must be True or False")
        if self.added_friction not in _ADDED_FRICTION:
            raise ValueError(
                f"added_friction = {self.added_friction!r} is out of range: "
                f"must be one of {sorted(_ADDED_FRICTION)}"
            )
        self.to_core().validate()  # C++ checks ranges; std::invalid_argument arrives as ValueError

    def replace(self, **changes: Any) -> Params:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def with_ratios(self, beta: float | None = None, frequency_ratio: float | None = None) -> Params:
        """A copy with the mass ratio and/or the frequency ratio set.

        Parameters
        ----------
        beta : float, optional
            Mass ratio ``m2 / m1`` (> 0); sets ``m2``.
        frequency_ratio : float, optional
            ``omega2 / omega1`` (> 0); sets ``k2 = (ratio * omega1)^2 m2``. Without it, ``k2`` is kept.
        """
        p = self
        if beta is not None:
            if not (math.isfinite(beta) and beta > 0):
                raise ValueError(f"beta = {beta!r} is out of range: must be finite and > 0")
            p = p.replace(m2=beta * p.m1)
        if frequency_ratio is not None:
            if not (math.isfinite(frequency_ratio) and frequency_ratio > 0):
                raise ValueError(f"frequency_ratio = {frequency_ratio!r} is out of range: must be finite and > 0")
            p = p.replace(k2=(frequency_ratio * p.omega1) ** 2 * p.m2)
        return p

    @property
    def beta(self) -> float:
        """Mass ratio ``m2 / m1`` [-]."""
        return self.m2 / self.m1

    @property
    def omega1(self) -> float:
        """Partial frequency of the bit on spring 3, ``sqrt(k1/m1)`` [rad/s]."""
        return math.sqrt(self.k1 / self.m1)

    @property
    def omega2(self) -> float:
        """Partial frequency of the striker on spring 6, ``sqrt(k2/m2)`` [rad/s]."""
        return math.sqrt(self.k2 / self.m2)

    @property
    def frequency_ratio(self) -> float:
        """``omega2 / omega1`` [-]; the paper's design rule wants 0.75-0.8."""
        return self.omega2 / self.omega1

    @property
    def static_friction(self) -> float:
        """Static friction force ``f_st = mu m1 g`` [N] (eq 3)."""
        return self.mu * self.m1 * self.g

    def to_core(self) -> _core.Params:
        """The C++ parameter struct (names match one to one)."""
        c = _core.Params()
        for name in _FLOAT_FIELDS:
            setattr(c, name, getattr(self, name))
        c.impact = self.impact
        c.added_friction = _ADDED_FRICTION[self.added_friction]
        return c


def parse_assignments(items: list[str] | tuple[str, ...]) -> dict[str, Any]:
    """``NAME=VALUE`` strings (the CLI's ``--set``) as keyword arguments for ``Params.replace``.

    Raises ``ValueError`` naming the item for a missing ``=``, an unknown field or a value that is not a number.
    """
    names = {f.name for f in dataclasses.fields(Params)}
    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--set {item!r} is out of range: expected NAME=VALUE")
        name, value = item.split("=", 1)
        if name not in names:
            raise ValueError(f"--set {item!r} is out of range: unknown parameter {name!r}; one of {sorted(names)}")
        if name == "impact":
            out[name] = value.lower() in ("1", "true", "yes", "on")
        elif name == "added_friction":
            out[name] = value
        else:
            try:
                out[name] = float(value)
            except ValueError:
                raise ValueError(f"--set {item!r} is out of range: {value!r} is not a number") from None
    return out
