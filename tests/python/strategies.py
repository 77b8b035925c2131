"""Hypothesis strategies for vibrodrill, in one helper: valid scenes and runs, and bad input of every kind.

Every generator is built from the core's field tables (``_core.Params.fields()``, ``_core.Options.fields()``: name,
kind, unit, lower bound, inclusiveness) and from the fields of :class:`vibrodrill.SolverOptions`, so that a parameter
or an option added to the core joins the generated tests without a line here: a real is drawn around its default
(the paper's case, section 4.2), a flag as a bool, a choice from the names its dataclass annotation lists (a
``Literal``), and each kind is broken in every way that kind allows (``FAMILIES``). ``PLAUSIBLE`` narrows the few
ranges that must stay near the paper's case for stick-slip and impacts to occur within a run of a few seconds.

Three settings profiles bound the cost: ``RUNS`` for properties that integrate, ``INPUTS`` for properties that only
convert arguments, ``FEW_EXAMPLES`` for the ``xfail`` properties (fewer examples, no shrinking: they only have to
fail until the fix lands). All are derandomized, so CI sees the same examples on every run;
``VIBRODRILL_HYPOTHESIS=thorough`` gives ten times the examples with a fresh seed each time, for a local hunt.
"""

from __future__ import annotations

import dataclasses
import math
import os
import typing
from typing import Any

import numpy as np
from hypothesis import HealthCheck, Phase, settings
from hypothesis import strategies as st

import vibrodrill as vd
from vibrodrill import _core

# ---------------------------------------------------------------------------------------------------------------
# Settings profiles

_THOROUGH = os.environ.get("VIBRODRILL_HYPOTHESIS", "") == "thorough"
_SCALE = 10 if _THOROUGH else 1
_COMMON: dict[str, Any] = {
    "deadline": None,  # wall time depends on the load of a shared machine: never a timing assertion
    "derandomize": not _THOROUGH,  # the same examples on every CI run
    "database": None,  # nothing written into the tree
    "suppress_health_check": [HealthCheck.too_slow, HealthCheck.filter_too_much],
    "print_blob": True,
}
settings.register_profile("vibrodrill-runs", max_examples=60 * _SCALE, **_COMMON)
settings.register_profile("vibrodrill-inputs", max_examples=100 * _SCALE, **_COMMON)
settings.register_profile("vibrodrill-known-failures", max_examples=25 * _SCALE,
                          phases=(Phase.explicit, Phase.generate), **_COMMON)
#: For properties that integrate: each example is a run of 0.5-4 s simulated, milliseconds of wall time.
RUNS = settings.get_profile("vibrodrill-runs")
#: For properties that only convert and check arguments (microseconds each).
INPUTS = settings.get_profile("vibrodrill-inputs")
#: For ``xfail(strict=True)`` properties: they stop at the first failing example today and shrink nothing.
FEW_EXAMPLES = settings.get_profile("vibrodrill-known-failures")

# ---------------------------------------------------------------------------------------------------------------
# The field tables

#: The core's field tables by name, in order: what ``Params`` and ``SolverOptions`` are built from.
PARAM_FIELDS: dict[str, _core.Field] = {f.name: f for f in _core.Params.fields()}
OPTION_FIELDS: dict[str, _core.Field] = {f.name: f for f in _core.Options.fields()}
#: The core option fields that ``SolverOptions`` exposes (the others stay at the core's defaults).
SOLVER_FIELDS: dict[str, _core.Field] = {f.name: OPTION_FIELDS[f.name] for f in dataclasses.fields(vd.SolverOptions)}

_PARAM_DEFAULTS = vd.Params()
_OPTION_DEFAULTS = vd.SolverOptions()

#: Ranges ``(low, high)`` [the field's unit] that keep a drawn scene near the paper's case, where a few seconds
#: show stick-slip and impacts. A real not listed is drawn within a factor 2 of its default; a range from 0 draws
#: exactly 0 one time in four (the inclusive bound), else log-uniformly above ``high / 1000``.
PLAUSIBLE: dict[str, tuple[float, float]] = {
    "m2": (30.0, 200.0),  # beta = m2/m1 from about 0.06 to 1.6
    "c2": (0.0, 500.0),
    "v": (0.2, 2.0),  # a slow drive sticks, a fast one slides and hits
    "mu": (0.2, 0.6),
    "g": (9.81, 9.81),
    "v_cr": (1.0, 4.0),
    "gap": (0.0, 0.04),
    "k0": (1e6, 1e8),  # a blow lasts pi sqrt(m2/k0): 2 to 40 ms
    "c0": (0.0, 1e3),
    # solver options, for runs of a few seconds
    "rtol": (1e-10, 1e-6),
    "atol": (1e-12, 1e-8),
    "max_step": (1e-3, 0.1),
    "epsilon": (1e-4, 1e-2),  # narrow enough to look like eq 3, wide enough for an explicit pair
    "fixed_step": (2e-5, 1e-4),  # below a tenth of the shortest blow of PLAUSIBLE["k0"]
}

#: The methods with an explicit Runge-Kutta pair (the only ones a fixed step or sign friction may use).
EXPLICIT_METHODS: tuple[str, ...] = ("dopri5", "verner")


def literal_names(cls: type, name: str) -> tuple[str, ...]:
    """The Python names of a choice field, read from its dataclass annotation (``Literal["a", "b"]``)."""
    names = typing.get_args(typing.get_type_hints(cls)[name])
    if not names or not all(isinstance(n, str) for n in names):
        raise TypeError(f"{cls.__name__}.{name} is a choice but its annotation lists no names: {names!r}")
    return tuple(names)


def _log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    if low == high:
        return st.just(low)
    return st.floats(math.log10(low), math.log10(high)).map(lambda e: float(10.0**e))


def _plausible_real(field: _core.Field, default: float) -> st.SearchStrategy[float]:
    low, high = PLAUSIBLE.get(field.name, (default / 2.0, default * 2.0))
    if low > 0.0:
        return _log_uniform(low, high)
    above = _log_uniform(high * 1e-3, high)
    return st.one_of(st.just(0.0), above, above, above) if field.inclusive else above


def _valid_value(field: _core.Field, cls: type, default: Any) -> st.SearchStrategy[Any]:
    """A valid value of one field, by its kind in the core's table."""
    if field.kind == "real":
        if default is None or default == 0.0:  # nothing to draw around: "not set" stays not set unless listed
            if field.name not in PLAUSIBLE:
                return st.just(default)
            value = _log_uniform(*PLAUSIBLE[field.name])
            return st.one_of(st.none(), value) if field.zero_means is not None else value
        return _plausible_real(field, float(default))
    if field.kind == "flag":
        return st.booleans()
    if field.kind == "choice":
        return st.sampled_from(literal_names(cls, field.name))
    return st.just(default)  # counts (the budgets) keep their defaults: a small budget is its own test


def _pinned(value: Any) -> st.SearchStrategy[Any]:
    return value if isinstance(value, st.SearchStrategy) else st.just(value)


# ---------------------------------------------------------------------------------------------------------------
# Valid scenes


def params(**fixed: Any) -> st.SearchStrategy[vd.Params]:
    """Valid ``Params`` near the paper's case, one draw per field of the core's table; ``fixed`` pins fields to a
    value or a strategy."""
    parts = {name: _pinned(fixed[name]) if name in fixed
             else _valid_value(field, vd.Params, getattr(_PARAM_DEFAULTS, name))
             for name, field in PARAM_FIELDS.items()}
    return st.fixed_dictionaries(parts).map(lambda kw: vd.Params(**kw))


@st.composite
def solver_options(draw: st.DrawFn, **fixed: Any) -> vd.SolverOptions:
    """Valid ``SolverOptions`` for a short run; ``fixed`` pins fields to a value or a strategy.

    Each field is drawn by the kind of its core field, the friction formulation first so that its companions
    agree with it: ``epsilon`` with regularised friction only, an explicit method and a fixed step with sign
    friction, the variational equations with switched friction only. A draw the core still refuses as a whole is
    rejected (the rules between options are the core's, not restated here).
    """

    def pick(name: str, strategy: st.SearchStrategy[Any] | None = None) -> Any:
        if name in fixed:
            return draw(_pinned(fixed[name]))
        if strategy is None:
            strategy = _valid_value(SOLVER_FIELDS[name], vd.SolverOptions, getattr(_OPTION_DEFAULTS, name))
        return draw(strategy)

    friction = pick("friction")
    values: dict[str, Any] = {"friction": friction}
    values["epsilon"] = pick("epsilon", _log_uniform(*PLAUSIBLE["epsilon"]) if friction == "regularised"
                             else st.none())
    step = _log_uniform(*PLAUSIBLE["fixed_step"])
    if friction == "sign":
        values["method"] = pick("method", st.sampled_from(EXPLICIT_METHODS))
        values["fixed_step"] = pick("fixed_step", step)
    else:
        values["method"] = pick("method")
        values["fixed_step"] = pick("fixed_step", st.one_of(st.none(), step)
                                    if values["method"] in EXPLICIT_METHODS else st.none())
    values["variational"] = pick("variational", st.booleans() if friction == "switched" else st.just(False))
    for name in SOLVER_FIELDS:
        if name not in values:
            values[name] = pick(name)
    opts = vd.SolverOptions(**values)
    try:
        opts.resolve(_PARAM_DEFAULTS)[0].to_core()
    except ValueError:
        from hypothesis import reject

        reject()
    return opts


#: How close to the gap [m] a launch of the striker may be drawn ("at_gap"): on it, or within a nanometre below,
#: moving in or out, where a contact guard starts at (or within rounding of) zero and the launch must start in the
#: mode its guards' derivatives say (C++ ``Integrator.ALaunchOnTheGapPulledInwardTouchesAtOnce``,
#: ``Integrator.ALaunchAHairBelowTheGapTouchesAtOnce``).
GAP_HAIR = 1e-9


@st.composite
def launch_states(draw: st.DrawFn, p: vd.Params) -> list[float]:
    """Initial states ``(x1, x2, x1', x2')`` [m, m, m/s, m/s] like the paper's launches: the steady slide
    (zeros), the bit at rest (``x1' = -v``: it starts in stick), the striker pulled back, any small state with
    the striker below the gap, or the striker on the gap or within ``GAP_HAIR`` below it."""
    kind = draw(st.sampled_from(("slide", "rest", "pulled", "any", "at_gap")))
    if kind == "slide":
        return [0.0, 0.0, 0.0, 0.0]
    if kind == "rest":
        return [0.0, 0.0, -p.v, 0.0]
    if kind == "pulled":
        return [0.0, -draw(st.floats(0.02, 0.08)), 0.0, 0.0]
    small = st.floats(-0.05, 0.05)
    if kind == "at_gap":
        below = draw(st.one_of(st.just(0.0), st.just(5e-324), st.floats(0.0, GAP_HAIR)))
        x2 = p.gap - below
    else:
        x2 = draw(st.floats(-0.08, p.gap))
    return [draw(small), x2, draw(st.floats(-p.v - 0.5, 0.5)), draw(st.floats(-1.0, 1.0))]


@dataclasses.dataclass(frozen=True)
class Scene:
    """One generated run: parameters, launch, options and span [s]."""

    params: vd.Params
    y0: list[float]
    options: vd.SolverOptions
    t_end: float

    def run(self, t_eval: Any = None, **changes: Any) -> vd.Result:
        """``simulate`` on this scene; ``changes`` replace options. ``t_eval`` defaults to 201 samples over the
        span (the default 1-ms grid overshoots ``t_end`` for many spans today: see test_properties.py)."""
        opts = self.options.replace(**changes) if changes else self.options
        samples = np.linspace(0.0, self.t_end, 201) if t_eval is None else t_eval
        return vd.simulate(self.params, t_end=self.t_end, y0=self.y0, t_eval=samples, options=opts)


@st.composite
def scenes(
    draw: st.DrawFn,
    params_strategy: st.SearchStrategy[vd.Params] | None = None,
    options_strategy: st.SearchStrategy[vd.SolverOptions] | None = None,
    t_end: st.SearchStrategy[float] | None = None,
) -> Scene:
    """A valid run: ``params()`` (or the given strategy), a launch for those parameters, ``solver_options()`` (or
    the given strategy) and a span of 0.5 to 4 s."""
    p = draw(params_strategy if params_strategy is not None else params())
    y0 = draw(launch_states(p))
    o = draw(options_strategy if options_strategy is not None else solver_options())
    return Scene(p, y0, o, draw(t_end if t_end is not None else st.floats(0.5, 4.0)))


# ---------------------------------------------------------------------------------------------------------------
# Bad input


@dataclasses.dataclass(frozen=True)
class Invalid:
    """A bad value for the argument ``name``, and how it is bad (its ``family``, a key of ``FAMILIES``)."""

    name: str
    value: Any
    family: str



#: An int no double holds.
HUGE_INT = 10**400

_WRONG_TYPES: st.SearchStrategy[Any] = st.one_of(
    st.text(max_size=5),
    st.sampled_from(["1.0", "False", "nan", "1e3"]),
    st.none(),
    st.booleans(),
    st.just(np.bool_(True)),
    st.complex_numbers(allow_nan=False, allow_infinity=False),
    st.just(np.complex128(1.0)),
    st.just([1.0]),
    st.just(np.array([1.0, 2.0])),
)


def _below_bound(field: _core.Field) -> st.SearchStrategy[Any]:
    """Numbers the table's lower bound refuses: below it, or on it when it is exclusive; 0 too where the core's 0
    means "not set" (a 0 given there would be read as not set)."""
    lower = float(field.lower)
    if field.kind == "count":
        return st.integers(max_value=math.ceil(lower) - 1)
    below = st.floats(max_value=lower, exclude_max=field.inclusive, allow_nan=False, allow_infinity=False)
    if not field.inclusive:
        below = st.one_of(st.just(lower), below)
    return st.one_of(st.just(0.0), below) if field.zero_means is not None else below


#: Ways to break a field, by the kinds of field each applies to.
FAMILIES: dict[str, tuple[str, ...]] = {
    "below_bound": ("real", "count"),  # below the table's lower bound, or on an exclusive one
    "non_finite": ("real", "count"),  # nan, inf, -inf
    "overflow": ("real", "count"),  # an int no double holds (10**400), 2**1024
    "wrong_type": ("real", "count"),  # str, None, bool, complex, a list, an array
    "fraction": ("count",),  # 2.7 for a count
    "not_a_bool": ("flag",),  # "False", 0, 1, None for a flag
    "unknown_name": ("choice",),  # a misspelt name, an int, None for a choice
}


#: The families of bad values of the wrong type (the rest are of the right type, out of range): the one rule of
#: ``vibrodrill._support.checks``, a value of the wrong type is a TypeError, of the right type out of range a
#: ValueError. A float that is not finite is not an integer either, so for a count it is of the wrong type.
TYPE_FAMILIES = ("wrong_type", "fraction", "not_a_bool")


def expected_error(family: str, value: Any, kind: str = "real") -> type[Exception]:
    """The error a bad ``value`` of ``family`` (for a field of ``kind``) must raise: ``TypeError`` for a value of
    the wrong type (``TYPE_FAMILIES``; a name that is not a str; a non-finite float for a count), else
    ``ValueError``."""
    if family in TYPE_FAMILIES or (family == "unknown_name" and not isinstance(value, str)):
        return TypeError
    if family == "non_finite" and kind == "count":
        return TypeError
    return ValueError


def _bad_values(field: _core.Field, family: str) -> st.SearchStrategy[Any]:
    if family == "below_bound":
        return _below_bound(field)
    if family == "non_finite":
        return st.sampled_from([math.nan, math.inf, -math.inf, np.float64("nan")])
    if family == "overflow":
        return st.sampled_from([HUGE_INT, -HUGE_INT, 2**1024])
    if family == "wrong_type":  # None is a value where the core's 0 means "not set" (an unbounded step)
        return _WRONG_TYPES.filter(lambda v: v is not None) if field.zero_means is not None else _WRONG_TYPES
    if family == "fraction":
        return st.one_of(st.just(2.7), st.just(np.float64(2.5)),
                         st.floats(1.0, 1e12).filter(lambda x: not x.is_integer()))
    if family == "not_a_bool":
        return st.one_of(st.sampled_from(["False", "True", "false", "0", ""]), st.integers(0, 1), st.none(),
                         st.just(0.0))
    if family == "unknown_name":
        names = _choice_names(field.name)
        return st.one_of(st.text(max_size=8).filter(lambda s: s not in names), st.integers(), st.none())
    raise ValueError(f"family = {family!r} is out of range: must be one of {sorted(FAMILIES)}")


def _choice_names(name: str) -> tuple[str, ...]:
    for cls in (vd.Params, vd.SolverOptions):
        if name in {f.name for f in dataclasses.fields(cls)}:
            return literal_names(cls, name)
    return ()


def applies(field: _core.Field, family: str, kind: str | None = None) -> bool:
    """Whether ``family`` (restricted to fields of ``kind``, if given) can break ``field``."""
    if field.kind not in FAMILIES[family] or (kind is not None and field.kind != kind):
        return False
    return family != "below_bound" or field.lower is not None


def invalid_values(fields: dict[str, _core.Field], family: str, kind: str | None = None) -> st.SearchStrategy[Invalid]:
    """Bad values of one family for any field of a core table (of one kind, if given)."""
    names = [name for name, f in fields.items() if applies(f, family, kind)]
    if not names:  # an empty strategy would pass vacuously
        raise ValueError(f"family = {family!r} is out of range: no field of kind {kind} in {sorted(fields)} has it")
    return st.one_of([st.builds(Invalid, st.just(n), _bad_values(fields[n], family), st.just(family)) for n in names])


def family_cases(fields: dict[str, _core.Field]) -> list[tuple[str, str]]:
    """Every ``(family, kind)`` pair that applies to at least one field of a table: the test matrix."""
    return [(fam, kind) for fam, kinds in FAMILIES.items() for kind in kinds
            if any(applies(f, fam, kind) for f in fields.values())]


def invalid_span(family: str) -> st.SearchStrategy[Any]:
    """Bad values of a span argument such as ``t_end`` (a real > 0, not a field of a core table): the families
    ``below_bound`` (<= 0), ``non_finite``, ``overflow`` and ``wrong_type`` of ``FAMILIES``."""
    if family == "below_bound":
        return st.one_of(st.just(0.0), st.just(-0.0), st.floats(max_value=0.0, allow_nan=False, allow_infinity=False))
    if family in ("non_finite", "overflow", "wrong_type"):
        return _bad_values(PARAM_FIELDS["m1"], family)  # m1 is a real > 0 like a span: the same bad values
    raise ValueError(f"family = {family!r} is out of range: must be one of below_bound, non_finite, overflow, "
                     "wrong_type")


def invalid_y0(family: str) -> st.SearchStrategy[Any]:
    """Bad initial states: ``"length"`` (not 4 numbers), ``"shape"`` (4 numbers in a 2-D array),
    ``"non_finite"``, ``"overflow"``, ``"wrong_type"`` (strings, complex, None, bools, nested, a dict)."""
    finite = st.floats(-1.0, 1.0)

    def one(bad: Any) -> st.SearchStrategy[list[Any]]:
        return st.integers(0, 3).map(lambda k: [bad if i == k else 0.0 for i in range(4)])

    if family == "length":
        return st.one_of(st.lists(finite, max_size=3), st.lists(finite, min_size=5, max_size=8), finite)
    if family == "shape":
        return st.sampled_from([(4, 1), (1, 4), (2, 2)]).map(lambda s: np.zeros(s).tolist())
    if family == "non_finite":
        return st.sampled_from([math.nan, math.inf, -math.inf]).flatmap(one)
    if family == "overflow":
        return one(HUGE_INT)
    if family == "wrong_type":
        return st.one_of(st.just("abcd"), st.just(["a", "b", "c", "d"]), one(1j), one(None), one("0"),
                         st.just([True, False, False, False]), st.just([[1.0], 0.0, 0.0, 0.0]),
                         st.just({"x1": 0.0}))
    raise ValueError(f"family = {family!r} is out of range: must be one of length, shape, non_finite, overflow, "
                     "wrong_type")


def invalid_t_eval(family: str, t_end: float) -> st.SearchStrategy[Any]:
    """Bad sample times for a run to ``t_end`` [s]: ``"unsorted"`` (decreasing or repeated), ``"outside"``
    (below 0 or beyond ``t_end``), ``"non_finite"``, ``"shape"`` (2-D or 0-D), ``"wrong_type"`` (strings, complex,
    None, bools, a set)."""
    inside = st.floats(0.0, t_end)
    if family == "unsorted":
        return st.one_of(st.lists(inside, min_size=2, max_size=6, unique=True).map(lambda v: sorted(v)[::-1]),
                         inside.map(lambda x: [x, x]))
    if family == "outside":
        return st.one_of(
            st.floats(max_value=-1e-300, allow_infinity=False).map(lambda x: [x, t_end]),
            st.floats(min_value=t_end * (1 + 1e-12), allow_infinity=False).map(lambda x: [0.0, x]),
        )
    if family == "non_finite":
        return st.sampled_from([[math.nan], [0.0, math.inf], [-math.inf, 0.0]])
    if family == "shape":
        return st.one_of(st.integers(1, 5).map(lambda n: np.linspace(0.0, t_end, 2 * n).reshape(2, n)),
                         st.just([[0.0], [t_end]]), st.just(np.array(t_end / 2)), st.just(t_end / 2))
    if family == "wrong_type":
        return st.one_of(st.just("abc"), st.just(["0.1"]), st.just([0.5j]), st.just([None]), st.just([False, True]),
                         st.just({0.0, t_end}))
    raise ValueError(f"family = {family!r} is out of range: must be one of unsorted, outside, non_finite, shape, "
                     "wrong_type")
