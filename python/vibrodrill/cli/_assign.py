"""``NAME=VALUE`` parsing for the commands' ``--set`` option."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

from ..params import Params


def parse_assignments(items: Sequence[str]) -> dict[str, Any]:
    """``NAME=VALUE`` strings (the CLI's ``--set``) as keyword arguments for ``Params.replace``.

    ``impact`` takes ``1/true/yes/on`` (anything else is False), ``added_friction`` a name, every other field
    a number in SI units.

    Raises
    ------
    ValueError
        Naming the item, for a missing ``=``, an unknown field or a value that is not a number.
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


def base_params(items: Sequence[str]) -> Params:
    """The paper's case with the ``--set`` overrides applied (validated)."""
    return Params().replace(**parse_assignments(items))
