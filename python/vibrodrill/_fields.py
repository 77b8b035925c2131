"""The core's field tables on the Python side: strict conversion of arguments into the core's types.

Each C++ struct of scalars lists its fields once (``cpp/include/vibrodrill/fields.hpp``); ``_core.Params.fields()``
and ``_core.Options.fields()`` return that table (name, kind, unit, doc, range) and the C++ ``validate()`` holds
every rule and every message. This module only converts, strictly, so that nothing is silently reinterpreted on
the way: a real is an int, a float or a numpy real (not a bool, not a str), a count is integral, a flag is a bool
or a numpy bool, a choice is one of the Python names of the core's enumerators. Anything else is a
``ValueError`` of the one form ``name = value is out of range: <range>``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from . import _core

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

E = TypeVar("E")

#: The largest count the core's ``long`` holds (LP64).
_COUNT_MAX = 2**63 - 1


def _reject(name: str, value: Any, range_text: str) -> ValueError:
    return ValueError(f"{name} = {value!r} is out of range: {range_text}")


def to_real(name: str, value: Any) -> float:
    """``value`` as a float: an int, a float or a numpy real; a bool or a str is refused."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise _reject(name, value, "must be a real number")
    return float(value)


def to_count(name: str, value: Any) -> int:
    """``value`` as an int: an integer (int, numpy integer, or a float with an integral value)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise _reject(name, value, "must be an integer")
    if isinstance(value, (float, np.floating)) and not (math.isfinite(value) and float(value).is_integer()):
        raise _reject(name, value, "must be an integer")
    n = int(value)
    if not -_COUNT_MAX - 1 <= n <= _COUNT_MAX:
        raise _reject(name, value, "must be an integer that fits the core's 64-bit count")
    return n


def to_flag(name: str, value: Any) -> bool:
    """``value`` as a bool: a bool or a numpy bool (not 0 or 1)."""
    if not isinstance(value, (bool, np.bool_)):
        raise _reject(name, value, "must be True or False")
    return bool(value)


def to_choice(name: str, value: Any, names: Mapping[str, Any]) -> str:
    """``value`` checked to be one of ``names`` (the Python names of a core enumeration)."""
    if not isinstance(value, str) or value not in names:
        raise _reject(name, value, f"must be one of {sorted(names)}")
    return value


def table(core_type: Any) -> dict[str, _core.Field]:
    """The field table of a core struct (``_core.Params``, ``_core.Options``, ...), by name, in order."""
    return {f.name: f for f in core_type.fields()}


def convert(field: _core.Field, value: Any, names: Mapping[str, Any] | None = None) -> Any:
    """A Python value converted strictly into the kind of a core field.

    ``None`` is kept for a field whose 0 means "not set" (``field.zero_means``, an unbounded or an adaptive step);
    a value given to such a field is checked against its range by the core here, since in the struct a 0 would
    read as "not set". Every other range is left to the core's ``validate()``.
    """
    if value is None and field.zero_means is not None:
        return None
    if field.kind == "real":
        x = to_real(field.name, value)
        if field.zero_means is not None:
            field.check(x)
        return x
    if field.kind == "count":
        return to_count(field.name, value)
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
        if value is None:
            value = 0.0  # what the core reads as "not set" (fields[f.name].zero_means)
        elif fields[f.name].kind == "choice":
            value = values[f.name][value]
        setattr(core, f.name, value)
    return core
