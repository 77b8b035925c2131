"""Model parameters (paper section 3.2, eqs 1-6) as a frozen dataclass over the core's ``Params``."""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

from .. import _core
from .._support import checks as _fields

AddedFrictionName = Literal["normal_force", "literal"]
#: The Python names of the core's ``AddedFriction`` enumerators.
ADDED_FRICTION: dict[str, _core.AddedFriction] = {
    "normal_force": _core.AddedFriction.NormalForce,
    "literal": _core.AddedFriction.Literal,
}
#: The core's field table of ``Params`` (name, kind, unit, doc, range): the one list of the fields.
FIELDS: dict[str, _core.Field] = _fields.table(_core.Params)
_CHOICES = {"added_friction": ADDED_FRICTION}
_FLOAT_FIELDS = tuple(name for name, f in FIELDS.items() if f.kind == "real")
_DEFAULT = _core.Params()  # the paper's case, as the core states it

#: What a change of the mass ratio ``beta`` alone keeps fixed (``Params.with_ratios``): the spring ``k2``
#: (so ``omega2 = sqrt(k2/m2)`` moves with ``m2``) or the frequency ratio ``omega2/omega1``.
Hold = Literal["k2", "frequency_ratio"]
HOLDS: tuple[str, ...] = ("k2", "frequency_ratio")
#: The one default, used by every sweep, continuation, design search and CLI command: beta sets ``m2`` and
#: nothing else, like any other parameter (README, "Modelling decisions").
DEFAULT_HOLD: Hold = "k2"
#: Axes that are not ``Params`` fields: ``beta = m2/m1`` sets ``m2``; ``frequency_ratio = omega2/omega1``
#: sets ``k2``. Applied after the plain fields, ``beta`` before ``frequency_ratio``.
DERIVED_AXES: tuple[str, ...] = ("beta", "frequency_ratio")
#: Every name accepted as an axis: the float fields, then the derived ones.
AXES: tuple[str, ...] = _FLOAT_FIELDS + DERIVED_AXES
_CONFLICTS = {"beta": "m2", "frequency_ratio": "k2"}


def check_hold(hold: Any) -> Hold:
    """``hold`` if it is one of ``HOLDS`` (what a change of ``beta`` alone keeps); else a ValueError naming it (a
    TypeError for a value that is not a str)."""
    return _fields.to_choice("hold", hold, HOLDS)  # type: ignore[return-value]


def check_axis_names(names: tuple[str, ...] | list[str], arg: str) -> None:
    """Refuse unknown axis names and the conflicting pairs ``beta``/``m2``, ``frequency_ratio``/``k2``."""
    for name in names:
        if name not in AXES:
            raise ValueError(f"{arg} axis {name!r} is out of range: must be one of {list(AXES)}")
    for derived, field_name in _CONFLICTS.items():
        if derived in names and field_name in names:
            raise ValueError(
                f"{arg} axes {derived!r} and {field_name!r} are out of range together: {derived!r} sets "
                f"{field_name!r}; sweep one of them"
            )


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

    m1: float = _DEFAULT.m1
    m2: float = _DEFAULT.m2
    k1: float = _DEFAULT.k1
    k2: float = _DEFAULT.k2
    c2: float = _DEFAULT.c2
    v: float = _DEFAULT.v
    mu: float = _DEFAULT.mu
    g: float = _DEFAULT.g
    v_cr: float = _DEFAULT.v_cr
    gap: float = _DEFAULT.gap
    k0: float = _DEFAULT.k0
    c0: float = _DEFAULT.c0
    impact: bool = _DEFAULT.impact
    added_friction: AddedFrictionName = "normal_force"  # the core's NormalForce (tests/python/core/test_fields.py)

    def __post_init__(self) -> None:
        # Strict conversion into the core's types; every range is the core's (std::invalid_argument arrives as
        # ValueError naming the field).
        _fields.convert_fields(self, FIELDS, _CHOICES)
        core = self.to_core()
        core.validate()
        # kept for simulate, which only reads it: building the struct again costs a tenth of a short run's call
        object.__setattr__(self, "_core", core)

    def __getstate__(self) -> dict[str, Any]:
        # the core's struct does not pickle; it is rebuilt on arrival (__setstate__)
        return {k: v for k, v in self.__dict__.items() if k != "_core"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        object.__setattr__(self, "_core", self.to_core())

    def _core_view(self) -> _core.Params:
        """The C++ parameter struct made when these parameters were, shared: to be read, never changed (a run
        reads it; :meth:`to_core` gives a struct of one's own)."""
        core: _core.Params = self.__dict__["_core"]
        return core

    def replace(self, **changes: Any) -> Params:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def with_ratios(
        self, beta: float | None = None, frequency_ratio: float | None = None, hold: Hold = DEFAULT_HOLD
    ) -> Params:
        """A copy with the mass ratio and/or the frequency ratio set: the one beta / frequency-ratio rule.

        Parameters
        ----------
        beta : float, optional
            Mass ratio ``beta = m2 / m1`` [-] (> 0); sets ``m2 = beta m1``.
        frequency_ratio : float, optional
            ``omega2 / omega1`` [-] (> 0); sets ``k2 = (ratio * omega1)^2 m2`` from the new ``m2``.
        hold : {"k2", "frequency_ratio"}
            What a change of ``beta`` alone keeps (README, "Modelling decisions"): ``"k2"`` (the default,
            ``DEFAULT_HOLD``) keeps the spring, so ``omega2`` changes with ``m2``; ``"frequency_ratio"`` keeps
            ``omega2 / omega1`` by scaling ``k2`` with ``m2``. Ignored when ``frequency_ratio`` is given.
        """
        check_hold(hold)
        p = self
        if beta is not None:
            if frequency_ratio is None and hold == "frequency_ratio":
                frequency_ratio = self.frequency_ratio
            b = _fields.to_real("beta", beta, "must be finite and > 0")
            if not (math.isfinite(b) and b > 0):
                raise _fields.reject("beta", beta, "must be finite and > 0")
            p = p.replace(m2=b * p.m1)
        if frequency_ratio is not None:
            r = _fields.to_real("frequency_ratio", frequency_ratio, "must be finite and > 0")
            if not (math.isfinite(r) and r > 0):
                raise _fields.reject("frequency_ratio", frequency_ratio, "must be finite and > 0")
            p = p.replace(k2=(r * p.omega1) ** 2 * p.m2)
        return p

    def with_axes(self, values: Mapping[str, float], hold: Hold = DEFAULT_HOLD) -> Params:
        """A copy with any axes set: ``Params`` fields, ``beta`` and ``frequency_ratio`` (``AXES``).

        Plain fields apply first, then ``beta`` (sets ``m2``; what else is kept follows ``hold``, as in
        :meth:`with_ratios`), then ``frequency_ratio`` (sets ``k2`` from the point's ``m2`` and ``omega1``).
        ``beta`` together with ``m2``, or ``frequency_ratio`` with ``k2``, is refused. This is the rule every
        sweep, continuation, design search, paper scene and CLI command uses.

        Raises
        ------
        ValueError
            For an unknown axis, a conflicting pair, or a value out of its parameter's range.
        """
        check_axis_names(tuple(values), "axes")
        plain = {k: v for k, v in values.items() if k not in DERIVED_AXES}
        p = self.replace(**plain) if plain else self
        if "beta" in values or "frequency_ratio" in values:
            p = p.with_ratios(beta=values.get("beta"), frequency_ratio=values.get("frequency_ratio"), hold=hold)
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
        return _fields.fill(_core.Params(), self, FIELDS, _CHOICES)



def check_box(base: Params, label: str, box: Mapping[str, tuple[float, float]], hold: Hold = DEFAULT_HOLD) -> None:
    """Refuse a box of axes (``{axis: (lo, hi)}``, ranges already checked) where the parameters leave their
    ranges: :meth:`Params.with_axes` at each of its corners, the message naming the box (``label``), the corner
    and the parameter's own message. The corners stand for the whole box: every field's range is an interval and
    every axis moves the fields it sets monotonically (``m2 = beta m1``, ``k2 = (ratio omega1)^2 m2``)."""
    for corner in itertools.product(*box.values()):
        values = dict(zip(box, corner))
        try:
            base.with_axes(values, hold)
        except ValueError as e:
            where = ", ".join(f"{k} = {v!r}" for k, v in values.items())
            shown = {k: tuple(v) for k, v in box.items()}
            raise ValueError(f"{label} = {shown!r} is out of range: at its corner {where}: {e}") from None
