"""Strict JSON out of the package's results: the one converter for every JSON file the package writes.

JSON has no NaN or infinity (``json.dumps`` writes the non-standard ``NaN`` / ``Infinity`` by default, which
``jq``, JavaScript and strict parsers reject), so a non-finite float is written as ``null``; numpy scalars become
Python numbers, tuples and arrays lists; any other type is refused (a ``repr`` would write a memory address or
an object dump into a file meant to be read and diffed).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np


def json_float(x: float) -> float | None:
    """``x`` as a float, or None when it is NaN or infinite."""
    return float(x) if math.isfinite(x) else None


def jsonable(value: Any) -> Any:
    """``value`` as plain JSON data (dicts, lists, str, int, float, bool, None), non-finite floats as None."""
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [jsonable(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return json_float(float(value))
    if value is None or isinstance(value, str):
        return value
    raise TypeError(f"{type(value).__name__} {value!r} has no JSON form: convert it before writing")


def write_json(path: str | Path, data: Any) -> None:
    """Write ``data`` to ``path`` as strict JSON (``allow_nan=False`` after :func:`jsonable`), indented."""
    Path(path).write_text(json.dumps(jsonable(data), indent=2, allow_nan=False) + "\n")
