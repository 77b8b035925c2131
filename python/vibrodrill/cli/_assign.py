"""``NAME=VALUE`` parsing for the commands' ``--set`` option, strict by the kind of each field of the core's table
(``vibrodrill.core.params.FIELDS``): a new parameter joins without an edit here."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from ..core.params import FIELDS, Params

#: The spellings of a flag (case-insensitive); anything else is refused, so ``impact=ture`` is an error, not False.
TRUE_WORDS: tuple[str, ...] = ("true", "yes", "on", "1")
FALSE_WORDS: tuple[str, ...] = ("false", "no", "off", "0")


def _convert(item: str, name: str, text: str) -> Any:
    kind = FIELDS[name].kind
    if kind == "flag":
        word = text.strip().lower()
        if word in TRUE_WORDS:
            return True
        if word in FALSE_WORDS:
            return False
        raise ValueError(f"--set {item!r} is out of range: {name} takes one of {list(TRUE_WORDS + FALSE_WORDS)}")
    if kind == "choice":
        return text  # Params refuses a name that is not one of the core's, listing them
    try:
        x = float(text) if kind == "real" else int(text)
    except ValueError:
        what = "a number" if kind == "real" else "an integer"
        raise ValueError(f"--set {item!r} is out of range: {text!r} is not {what}") from None
    if isinstance(x, float) and math.isinf(x) and "inf" not in text.lower():
        raise ValueError(f"--set {item!r} is out of range: {text!r} overflows a double")
    return x


def parse_assignments(items: Sequence[str]) -> dict[str, Any]:
    """``NAME=VALUE`` strings (the CLI's ``--set``) as keyword arguments for ``Params.replace``.

    A flag (``impact``) takes ``true/yes/on/1`` or ``false/no/off/0``, a choice (``added_friction``) a name, every
    other field a number in SI units. Ranges are the core's (``Params`` checks them).

    Raises
    ------
    ValueError
        Naming the item: a missing ``=``, an unknown name (listing the valid ones), a misspelt flag (listing its
        spellings), a value that is not a number or overflows.
    """
    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--set {item!r} is out of range: expected NAME=VALUE")
        name, text = item.split("=", 1)
        name = name.strip()
        if name not in FIELDS:
            raise ValueError(f"--set {item!r} is out of range: unknown parameter {name!r}; one of {sorted(FIELDS)}")
        out[name] = _convert(item, name, text.strip())
    return out


def base_params(items: Sequence[str]) -> Params:
    """The paper's case with the ``--set`` overrides applied (validated)."""
    return Params().replace(**parse_assignments(items))
