"""``NAME=VALUE`` parsing for the commands' ``--set`` option, strict by the kind of each field of the core's table
(``vibrodrill.core.params.FIELDS``): a new parameter joins without an edit here. ``beta`` and ``frequency_ratio`` are
accepted too and applied through the one axis rule (``Params.with_axes``, with the command's ``--hold``)."""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence
from typing import Any

from ..core.params import DEFAULT_HOLD, DERIVED_AXES, FIELDS, Hold, Params

#: Every name ``--set`` takes: the core's fields, then the derived axes.
NAMES: tuple[str, ...] = (*FIELDS, *DERIVED_AXES)
#: What a derived axis is, for a refusal that must say what it takes.
_DERIVED_DOC = {"beta": "mass ratio m2/m1 [-]; must be finite and > 0",
                "frequency_ratio": "frequency ratio omega2/omega1 [-]; must be finite and > 0"}


def _takes(name: str) -> str:
    """``m2 (striker mass [kg]; must be finite and > 0)``: what ``--set NAME=`` takes, for a refusal."""
    f = FIELDS.get(name)
    doc = _DERIVED_DOC[name] if f is None else f"{f.doc} [{f.unit}]; {f.range}" if f.unit else f"{f.doc}; {f.range}"
    return f"{name} takes a number: {doc}"


def unknown_name(item: str, name: str) -> ValueError:
    """The refusal of an unknown ``--set`` name: the nearest known one, then every name."""
    near = difflib.get_close_matches(name, NAMES, n=1, cutoff=0.5)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    names = ", ".join(map(repr, NAMES))
    return ValueError(f"--set {item!r}: unknown parameter {name!r}{hint}; the parameters are {names}")

#: The spellings of a flag (case-insensitive); anything else is refused, so ``impact=ture`` is an error, not False.
TRUE_WORDS: tuple[str, ...] = ("true", "yes", "on", "1")
FALSE_WORDS: tuple[str, ...] = ("false", "no", "off", "0")


def _convert(item: str, name: str, text: str) -> Any:
    kind = "real" if name in DERIVED_AXES else FIELDS[name].kind
    if kind == "flag":
        word = text.strip().lower()
        if word in TRUE_WORDS:
            return True
        if word in FALSE_WORDS:
            return False
        raise ValueError(f"--set {item!r}: {text!r} is not a flag; {name} takes one of "
                         f"{list(TRUE_WORDS + FALSE_WORDS)}")
    if kind == "choice":
        return text  # Params refuses a name that is not one of the core's, listing them
    try:
        x = float(text) if kind == "real" else int(text)
    except ValueError:
        what = "a number" if kind == "real" else "an integer"
        raise ValueError(f"--set {item!r}: {text!r} is not {what}; {_takes(name)}") from None
    if isinstance(x, float) and math.isinf(x) and "inf" not in text.lower():
        raise ValueError(f"--set {item!r} is out of range: {text!r} overflows a double; {_takes(name)}")
    return x


def parse_assignments(items: Sequence[str]) -> dict[str, Any]:
    """``NAME=VALUE`` strings (the CLI's ``--set``) as keyword arguments for ``Params.replace``.

    A flag (``impact``) takes ``true/yes/on/1`` or ``false/no/off/0``, a choice (``added_friction``) a name, every
    other field, and ``beta`` and ``frequency_ratio``, a number in SI units. Ranges are the core's (``Params``
    checks them).

    Raises
    ------
    ValueError
        Naming the item: a missing ``=``, an unknown name (the nearest known one, and every name), a misspelt flag
        (listing its spellings), a value that is not a number (saying what the name takes) or overflows.
    """
    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--set {item!r}: expected NAME=VALUE, e.g. --set m2=75")
        name, text = item.split("=", 1)
        name = name.strip()
        if name not in NAMES:
            raise unknown_name(item, name)
        out[name] = _convert(item, name, text.strip())
    return out


def base_params(items: Sequence[str], hold: Hold = DEFAULT_HOLD) -> Params:
    """The paper's case with the ``--set`` overrides applied (validated): the fields first, then ``beta`` and
    ``frequency_ratio`` through ``Params.with_axes`` with ``hold`` (what ``beta`` keeps besides ``m1``)."""
    values = parse_assignments(items)
    derived = {k: values.pop(k) for k in DERIVED_AXES if k in values}
    p = Params().replace(**values)
    if not derived:
        return p
    for axis, written in (("beta", "m2"), ("frequency_ratio", "k2")):
        if axis in derived and written in values:
            raise ValueError(f"--set {axis}= and --set {written}= are out of range together: {axis} sets {written}; "
                             "give one of them")
    return p.with_axes(derived, hold)
