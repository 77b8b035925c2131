"""Checks at the door of the package's own functions: the argument types, and the arguments the core never sees.

The core's ``validate()`` holds the rules on parameters and solver options (:mod:`._fields` converts into them);
what is checked here is what only the Python layer takes: the ``Result`` or ``Params`` a function is handed, a
sweep's grid values, a count of grid points, a tolerance of a Newton solve. Every failure names the argument: a
``TypeError`` for the wrong kind of object, a ``ValueError`` of the one form ``name = value is out of range:
<range>`` for a wrong value.
"""

from __future__ import annotations

import math
import sys
from typing import Any, TypeVar

from ._fields import to_count, to_real

T = TypeVar("T")


def check_type(name: str, value: Any, cls: type[T]) -> T:
    """``value`` if it is a ``cls``; else a ``TypeError`` naming the argument, the expected and the given type.

    Without it a ``None`` or a ``dict`` handed to ``summarize`` fails deep inside with an ``AttributeError``.
    """
    if not isinstance(value, cls):
        raise TypeError(f"{name} must be a {_public_name(cls)}, not {type(value).__name__}")
    return value


def _public_name(cls: type) -> str:
    """``vibrodrill.Result`` for a type the top level exports, else its full name (``...paper.scenes.Config``)."""
    top = sys.modules.get("vibrodrill")
    if top is not None and getattr(top, cls.__name__, None) is cls:
        return f"vibrodrill.{cls.__name__}"
    return f"{cls.__module__}.{cls.__qualname__}"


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
    """A one-dimensional sequence of finite reals as floats, each converted strictly (``name[i]`` in messages).

    ``np.asarray(values, dtype=float)`` would take ``"1.5"`` and ``True`` as numbers and flatten a nested list.
    """
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__") or getattr(values, "ndim", 1) != 1:
        raise ValueError(f"{name} = {values!r} is out of range: must be a 1-D sequence of numbers")
    return [finite_real(f"{name}[{i}]", v) for i, v in enumerate(values)]
