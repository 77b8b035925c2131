"""The core's field tables on the Python side: strict conversion of arguments into the core's types.

Each C++ struct of scalars lists its fields once (``cpp/include/vibrodrill/fields.hpp``); ``_core.Params.fields()``
and ``_core.Options.fields()`` return that table (name, kind, unit, doc, range) and the C++ ``validate()`` holds
every rule and every message. This module only converts, strictly, so that nothing is silently reinterpreted on
the way: a real is an int, a float or a numpy real (not a bool, not a str), a count is integral, a flag is a bool
or a numpy bool, a choice is one of the Python names of the core's enumerators, an array is a sequence or array of
reals. One rule for what is refused:

- a value of the wrong type is an ``ArgumentTypeError`` (a ``TypeError``) of the one form
  ``name = value has type T: must be <what>``: a str, ``None``, a complex, a bool (not a number) where a real is
  expected, a float without an integral value where a count is, anything but a bool where a flag is, anything but
  a str where a choice is; in an array, any element that is not a real (``y0 = [True, 0, 0, 0]`` names
  ``y0[0]``), a masked array, a ragged nesting, a dict or a set;
- a value of the right type out of its range is a ``ValueError`` of the one form
  ``name = value is out of range: <range>``: a real too large for a double, a count too large for the core, a
  choice's name it does not know, an array of reals of the wrong shape or length, and every range the core's
  ``validate()`` checks.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from .. import _core

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

E = TypeVar("E")
T = TypeVar("T")

#: The largest count the core's ``long`` holds (LP64).
_COUNT_MAX = 2**63 - 1


def value_text(value: Any) -> str:
    """``repr(value)``, bounded: an int too large for a double reads as ``1.000e+400`` (Python refuses to print
    ints of more than 4300 digits, and a message should not be a page of them)."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 1023:
        exponent = int(math.log10(abs(value)))
        mantissa = abs(value) // 10 ** (exponent - 3)
        return f"{'-' if value < 0 else ''}{mantissa // 1000}.{mantissa % 1000:03d}e+{exponent}"
    text = repr(value)
    return text if len(text) <= 200 else text[:120] + f"... ({len(text)} characters)"


def reject(name: str, value: Any, range_text: str) -> ValueError:
    """The one form of every range message: ``name = value is out of range: <range>``."""
    return ValueError(f"{name} = {value_text(value)} is out of range: {range_text}")


class ArgumentTypeError(TypeError):
    """A value of the wrong type for a named argument (``name = value has type T: must be <what>``): the user's
    input at fault, which the CLI reports in one line like a ``ValueError``, unlike a ``TypeError`` of a bug."""


def wrong_type(name: str, value: Any, what: str, type_text: str | None = None) -> ArgumentTypeError:
    """The one form of every type message: ``name = value has type T: must be <what>`` (``T`` the value's type, or
    ``type_text``: an array's ``ndarray of bool``)."""
    return ArgumentTypeError(f"{name} = {value_text(value)} has type {type_text or type(value).__name__}: "
                             f"must be {what}")


def require(name: str, value: Any, cls: type[T], what: str | None = None) -> T:
    """``value`` if it is a ``cls``; else the one ``TypeError`` of the package, naming the argument, the value, its
    type and the type it must be (``what``, by default ``vibrodrill.X`` for a type the top level exports).

    Without it a ``None`` or a ``dict`` handed to ``summarize`` fails deep inside with an ``AttributeError``.
    """
    if not isinstance(value, cls):
        raise wrong_type(name, value, what or "a " + _public_name(cls))
    return value


def _public_name(cls: type) -> str:
    """``vibrodrill.Result`` for a type the top level exports, else its full name (``...paper.scenes.Config``)."""
    top = sys.modules.get("vibrodrill")
    if top is not None and getattr(top, cls.__name__, None) is cls:
        return f"vibrodrill.{cls.__name__}"
    return f"{cls.__module__}.{cls.__qualname__}"


def _is_real(value: Any) -> bool:
    """An int, a float or a numpy real: not a bool (True is no number here), a str, a complex or None."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def to_real(name: str, value: Any, range_text: str = "must be finite") -> float:
    """``value`` as a float: an int, a float or a numpy real (else ``ArgumentTypeError``); an int too large for a
    double is out of ``range_text`` (the field's range)."""
    if not _is_real(value):
        raise wrong_type(name, value, "a real number")
    try:
        return float(value)
    except OverflowError:
        raise reject(name, value, f"{range_text} (it overflows a double)") from None


def to_count(name: str, value: Any) -> int:
    """``value`` as an int: an integer (int, numpy integer, or a float with an integral value; else
    ``ArgumentTypeError``), out of range when the core's 64-bit count cannot hold it."""
    if not _is_real(value) or (isinstance(value, (float, np.floating))
                               and not (math.isfinite(value) and float(value).is_integer())):
        raise wrong_type(name, value, "an integer")
    n = int(value)
    if not -_COUNT_MAX - 1 <= n <= _COUNT_MAX:
        raise reject(name, value, "must be an integer that fits the core's 64-bit count")
    return n


def to_reals(name: str, value: Any, range_text: str, ndim: int = 1) -> np.ndarray:
    """``value`` as an ``ndim``-dimensional float64 array, strictly: a sequence or an array of ints, floats or numpy
    reals. A string, a masked array, a dict, a set, a ragged nesting, or an element that is not a real (a bool, a
    complex, a str, None: ``name[i]`` names it) is an ``ArgumentTypeError`` naming what it must be
    (``range_text``); reals in any other number of dimensions are out of ``range_text`` (a ``ValueError``). The
    values themselves (finite, ordered, ...) and the length are the caller's or the core's to check."""
    what = range_text.removeprefix("must be ")
    if isinstance(value, (str, bytes, Mapping, set, frozenset)):
        raise wrong_type(name, value, what)
    if isinstance(value, np.ma.MaskedArray):  # np.asarray drops the mask: the masked entries would be used
        raise wrong_type(name, value, f"{what}, not a masked array (fill it or drop the masked entries first)")
    try:
        a = np.asarray(value)
    except (ValueError, TypeError):  # a ragged sequence: numpy's own message names nothing
        raise _non_real(name, value) or wrong_type(name, value, f"{what} (a ragged nesting is not one)") from None
    if a.dtype.kind == "O" and a.size and _non_real(name, value) is None:  # reals numpy keeps as objects: 10**400
        a = np.array([to_real(name + "".join(f"[{i}]" for i in index), a[index], "must be finite")
                      for index in np.ndindex(a.shape)]).reshape(a.shape)
    if not (a.dtype.kind in "iuf" or (a.size == 0 and a.dtype.kind in "iufO")):
        raise _non_real(name, value) or wrong_type(name, value, what, f"ndarray of {a.dtype}")
    if a.ndim != ndim:
        raise reject(name, value, range_text)
    if not isinstance(value, np.ndarray) and a.size and _holds_bools(value):
        raise _non_real(name, value) or wrong_type(name, value, what)  # numpy reads True as 1 among numbers
    return np.ascontiguousarray(a, dtype=np.float64)


_BOOLS = (bool, np.bool_)


def _holds_bools(value: Any) -> bool:
    """Whether a sequence numpy read as numbers holds a bool anywhere (``[True, 0, 0, 0]`` reads as ints)."""
    items = value if isinstance(value, (list, tuple)) else np.asarray(value, dtype=object).ravel().tolist()
    types = set(map(type, items))
    if types & {list, tuple}:  # nested: look at every element
        types = set(map(type, np.asarray(value, dtype=object).ravel().tolist()))
    return bool(types & set(_BOOLS))


def _non_real(name: str, value: Any) -> ArgumentTypeError | None:
    """The type error naming the first element of a (nested) sequence that is not a real (``name[1] = 1j``), or
    None when every element is one (or ``value`` is an array: its dtype says it all)."""
    if isinstance(value, np.ndarray):
        return None
    try:
        items = np.asarray(value, dtype=object)
    except (ValueError, TypeError):
        return None
    for index in np.ndindex(items.shape):
        if not _is_real(items[index]):
            return wrong_type(name + "".join(f"[{i}]" for i in index), items[index], "a real number")
    return None


def to_flag(name: str, value: Any) -> bool:
    """``value`` as a bool: a bool or a numpy bool (not 0 or 1: else ``ArgumentTypeError``)."""
    if not isinstance(value, (bool, np.bool_)):
        raise wrong_type(name, value, "True or False")
    return bool(value)


def to_choice(name: str, value: Any, names: Mapping[str, Any] | Sequence[str]) -> str:
    """``value`` checked to be one of ``names`` (the Python names of a core enumeration, listed sorted; or a
    sequence of names, listed in its order): a str (else ``ArgumentTypeError``) among them (else ``ValueError``)."""
    listed = sorted(names) if isinstance(names, Mapping) else list(names)
    if not isinstance(value, str):
        raise wrong_type(name, value, f"one of {listed}")
    if value not in names:
        raise reject(name, value, f"must be one of {listed}")
    return value


def table(core_type: Any) -> dict[str, _core.Field]:
    """The field table of a core struct (``_core.Params``, ``_core.Options``, ...), by name, in order."""
    return {f.name: f for f in core_type.fields()}


def convert(field: _core.Field, value: Any, names: Mapping[str, Any] | None = None) -> Any:
    """A Python value converted strictly into the kind of a core field.

    ``None`` is kept for a field whose 0 means "not set" (``field.zero_means``: an unbounded or an adaptive step, a
    budget scaled with the run);
    a value given to such a field is checked against its range by the core here, since in the struct a 0 would
    read as "not set". Every other range is left to the core's ``validate()``.
    """
    if value is None and field.zero_means is not None:
        return None
    if field.kind == "real":
        x = to_real(field.name, value, field.range)
        if field.zero_means is not None:
            field.check(x)
        return x
    if field.kind == "count":
        n = to_count(field.name, value)
        if field.zero_means is not None:
            field.check(n)
        return n
    if field.kind == "flag":
        return to_flag(field.name, value)
    if names is None:
        raise TypeError(f"field {field.name!r} is a choice: convert() needs its names")
    return to_choice(field.name, value, names)


def convert_fields(
    obj: DataclassInstance, fields: Mapping[str, _core.Field], names: Mapping[str, Mapping[str, Any]]
) -> None:
    """Convert each field of a frozen dataclass in place, strictly, following the core's table."""
    for f in dataclasses.fields(obj):
        value = convert(fields[f.name], getattr(obj, f.name), names.get(f.name))
        object.__setattr__(obj, f.name, value)


def fill(
    core: E, obj: DataclassInstance, fields: Mapping[str, _core.Field], values: Mapping[str, Mapping[str, Any]]
) -> E:
    """Set the core struct's fields from a converted dataclass: a choice through ``values``, ``None`` as 0."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if value is None:  # what the core reads as "not set" (fields[f.name].zero_means)
            value = 0 if fields[f.name].kind == "count" else 0.0
        elif fields[f.name].kind == "choice":
            value = values[f.name][value]
        setattr(core, f.name, value)
    return core


# ---------------------------------------------------------------------------------------------------------------
# Values only the Python layer takes (a sweep's grid values, a count of grid points, a Newton tolerance): the core
# never sees them, so their ranges are checked here, in the one message form.


def finite_real(name: str, value: Any) -> float:
    """``value`` as a finite float (strictly converted: a bool, a str or a complex is refused)."""
    x = to_real(name, value)
    if not math.isfinite(x):
        raise ValueError(f"{name} = {value!r} is out of range: must be finite")
    return x


def positive_real(name: str, value: Any) -> float:
    """``value`` as a finite float > 0."""
    x = finite_real(name, value)
    if not x > 0:
        raise ValueError(f"{name} = {value!r} is out of range: must be finite and > 0")
    return x


def count_at_least(name: str, value: Any, minimum: int) -> int:
    """``value`` as an int >= ``minimum`` (an int, a numpy integer or an integral float; 2.7 is refused)."""
    n = to_count(name, value)
    if n < minimum:
        raise ValueError(f"{name} = {value!r} is out of range: must be an integer >= {minimum}")
    return n


def finite_reals(name: str, values: Any) -> list[float]:
    """A one-dimensional sequence of finite reals as floats, converted strictly by ``to_reals`` (``name[i]`` in
    messages).

    ``np.asarray(values, dtype=float)`` would take ``"1.5"`` and ``True`` as numbers and flatten a nested list.
    """
    a = to_reals(name, values, "must be a 1-D sequence of numbers")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise reject(f"{name}[{bad[0]}]", float(a[bad[0]]), "must be finite")
    return a.tolist()


def check_range(label: str, rng: Any) -> tuple[float, float]:
    """A ``(low, high)`` pair of finite reals with ``low < high`` (``label``, e.g. ``axes['beta']``, names it)."""
    if isinstance(rng, (str, bytes, Mapping, set, frozenset)):
        raise wrong_type(label, rng, "a pair (low, high)")
    if np.ndim(rng) != 1 or len(rng) != 2:
        raise ValueError(f"{label} = {rng!r} is out of range: must be a pair (low, high)")
    lo, hi = finite_real(f"{label}[0]", rng[0]), finite_real(f"{label}[1]", rng[1])
    if not hi > lo:
        raise ValueError(f"{label} = {rng!r} is out of range: must have low < high")
    return lo, hi


def check_resolution(resolution: Any, bytes_each: float = 0.0) -> tuple[int, int]:
    """Values per axis of a two-axis grid: one int for both, or a pair (each >= 2), of at most ``MAX_WORK_UNITS``
    cells in all and ``bytes_each`` per cell within ``MAX_WORK_BYTES`` (:func:`check_work`)."""
    if isinstance(resolution, (tuple, list)):
        if len(resolution) != 2:
            raise ValueError(f"resolution = {resolution!r} is out of range: must be an int or a pair of ints")
        nx, ny = (count_at_least(f"resolution[{k}]", r, 2) for k, r in enumerate(resolution))
    else:
        nx = ny = count_at_least("resolution", resolution, 2)
    check_work("resolution", repr(resolution), nx * ny, bytes_each, "cells")
    return int(nx), int(ny)


STATE_TEXT = "must be 4 real numbers (x1, x2, x1', x2'), shape (4,)"


def to_state(name: str, value: Any, finite: bool = False) -> np.ndarray:
    """A state ``y = (x1, x2, x1', x2')`` [m, m, m/s, m/s] as a float64 array of shape exactly (4,) (a (4, 1)
    array is refused, not flattened). With ``finite`` each value must be a finite real too, and a message names
    the entry at fault (``y0[2]``): for a state that many runs start from, checked once rather than failing in
    every run; a single run leaves that check to the core."""
    if finite:
        values = finite_reals(name, value)
        if len(values) != 4:
            raise reject(name, value, STATE_TEXT.replace("real", "finite"))
        return np.array(values, dtype=np.float64)
    y = to_reals(name, value, STATE_TEXT)
    if y.shape != (4,):
        raise reject(name, value, STATE_TEXT)
    return y


#: The most units of work (grid points, cells, seeds, continuation points) one call takes, and the most memory
#: [bytes] its bookkeeping may be estimated to hold: above either, the call is refused before anything is
#: allocated. A million units is days of runs on one machine; 2**31 bytes is the core's sample cap's order.
MAX_WORK_UNITS = 2**20
MAX_WORK_BYTES = 2**31


def memory_text(n_bytes: float) -> str:
    """``"2.15 GB"``, ``"512 bytes"``: a memory size for a message (decimal units, as the core writes them)."""
    for unit in ("bytes", "kB", "MB", "GB", "TB", "PB"):
        if n_bytes < 1000.0 or unit == "PB":
            return f"{n_bytes:.3g} {unit}"
        n_bytes /= 1000.0
    raise AssertionError("unreachable")


def check_work(name: str, shown: str, units: int, bytes_each: float, unit: str) -> int:
    """``units`` (the count of ``unit`` an argument asks for) if it is within ``MAX_WORK_UNITS`` and its estimated
    bookkeeping (``bytes_each`` per unit) within ``MAX_WORK_BYTES``; else a ``ValueError`` naming the argument
    (``name = shown``), the count and the memory. Call it before the work's lists are made."""
    memory = float(units) * bytes_each if units < 2**1000 else math.inf
    if units > MAX_WORK_UNITS or memory > MAX_WORK_BYTES:
        raise ValueError(f"{name} = {shown} is out of range: it asks for {units} {unit}, about "
                         f"{memory_text(memory)} of bookkeeping before the first run; the bound is "
                         f"{MAX_WORK_UNITS} {unit} and {memory_text(MAX_WORK_BYTES)}")
    return units


def renamed(e: ValueError, names: Mapping[str, tuple[str, str]]) -> ValueError:
    """A message about a value the caller did not pass under that name (``name = value is out of range: ...``, from
    a run or a stage the entry point derives) naming what the caller wrote instead, with the role it was checked
    in: ``names`` maps the message's name to ``(the caller's name, the role)`` (``lyapunov_exponents``: the
    transient run's ``t_end`` is the caller's ``t_transient``; the atlas: a boundary option's ``seeds`` is its
    ``boundary_options['seeds']``). Any other message is returned unchanged."""
    text = str(e)
    for core_name, (name, role) in names.items():
        if text.startswith(core_name + " = "):
            head, sep, rest = text[len(core_name):].partition(" is out of range: ")
            if sep:
                return ValueError(f"{name}{head} is out of range (as {role}): {rest}")
    return e
