"""Short text and HTML views of the result types: one line in a shell, one small table in a notebook.

A result type opts in with two lines in its class body::

    __repr__ = short_repr
    _repr_html_ = html_repr

and, to choose what is shown, a method ``_display_rows(self) -> list[tuple[str, Any]]`` (default: the
dataclass's public fields). Every value goes through :func:`brief`: an array shows its dtype and shape (a short
one its values), a numpy scalar a plain number, a long container its length, so neither view ever dumps data.
"""

from __future__ import annotations

import dataclasses
import html
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

#: Arrays with at most this many elements (1-d) show their values; longer ones their dtype and shape.
SHORT_ARRAY = 6
#: Dicts of scalars with at most this many entries show them; larger ones their size.
SHORT_DICT = 12


def brief(value: Any) -> str:
    """``value`` as a few characters: numbers with 6 significant digits, arrays as ``float64 (5001, 4)``.

    >>> import numpy as np
    >>> brief(np.float64(2.5)), brief(np.zeros((5001, 4))), brief(np.array([1.0, 2.0]))
    ('2.5', 'float64 array (5001, 4)', '[1, 2]')
    """
    if isinstance(value, np.ndarray):
        if value.ndim == 1 and value.size <= SHORT_ARRAY:
            return "[" + ", ".join(brief(v) for v in value.tolist()) + "]"
        return f"{value.dtype} array {value.shape}"
    if isinstance(value, np.generic):
        return brief(value.item())
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{value:.6g}" if math.isfinite(value) else str(value)
    if isinstance(value, complex):
        return f"{value.real:.4g}{value.imag:+.4g}j"
    if isinstance(value, str):
        return repr(value) if len(value) <= 60 else repr(value[:57] + "...")
    if isinstance(value, (tuple, list)):
        return _brief_sequence(value)
    if isinstance(value, Mapping):
        if len(value) <= SHORT_DICT and all(_is_scalar(v) for v in value.values()):
            return "{" + ", ".join(f"{k}: {brief(v)}" for k, v in value.items()) + "}"
        return f"dict of {len(value)}"
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        if type(value).__repr__ is short_repr:
            return type(value).__name__
        if all(f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING
               for f in dataclasses.fields(value)):
            return _changed_fields(value)
        r = repr(value)
        return r if len(r) <= 80 else type(value).__name__
    return type(value).__name__


def _is_scalar(v: Any) -> bool:
    return v is None or isinstance(v, (bool, int, float, complex, str, np.generic))


def _brief_sequence(seq: tuple[Any, ...] | list[Any]) -> str:
    open_, close = ("(", ")") if isinstance(seq, tuple) else ("[", "]")
    if len(seq) <= SHORT_ARRAY and all(_is_scalar(v) for v in seq):
        inner = ", ".join(brief(v) for v in seq)
        return open_ + inner + ("," if len(seq) == 1 and open_ == "(" else "") + close
    kinds = sorted({type(v).__name__ for v in seq})
    return f"{len(seq)} x {'/'.join(kinds)}" if seq else open_ + close


def _changed_fields(obj: Any) -> str:
    """``Params(m2=150, v_cr=3)``: a dataclass by the fields that differ from their defaults (all if it has
    fields without one)."""
    shown = []
    for f in dataclasses.fields(obj):
        if f.name.startswith("_") or not f.repr:
            continue
        v = getattr(obj, f.name)
        if f.default is not dataclasses.MISSING and _same(v, f.default):
            continue
        shown.append(f"{f.name}={brief(v)}")
    return f"{type(obj).__name__}({', '.join(shown)})"


def _same(a: Any, b: Any) -> bool:
    try:
        return bool(a == b) or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))
    except (TypeError, ValueError):
        return False


def rows(obj: Any) -> list[tuple[str, str]]:
    """The (name, brief value) pairs shown for ``obj``: its ``_display_rows()``, else its public fields."""
    get = getattr(obj, "_display_rows", None)
    pairs = get() if get is not None else [
        (f.name, getattr(obj, f.name)) for f in dataclasses.fields(obj) if not f.name.startswith("_") and f.repr
    ]
    return [(name, v if isinstance(v, _Text) else brief(v)) for name, v in pairs]


class _Text(str):
    """A row value already written as text (shown as it is, without the quotes of a string)."""


def text(s: str) -> str:
    """Mark ``s`` as a row's finished text (``rows`` would otherwise quote it as a string value)."""
    return _Text(s)


def short_repr(obj: Any) -> str:
    """``Name(field=brief, ...)`` on one line."""
    return f"{type(obj).__name__}({', '.join(f'{k}={v}' for k, v in rows(obj))})"


def html_repr(obj: Any) -> str:
    """A two-column HTML table of :func:`rows`, the type's name as its caption (Jupyter's ``_repr_html_``)."""
    body = "".join(
        f'<tr><th style="text-align:left">{html.escape(k)}</th>'
        f'<td style="text-align:left">{html.escape(v)}</td></tr>'
        for k, v in rows(obj)
    )
    caption = f'<caption style="text-align:left"><b>{html.escape(type(obj).__name__)}</b></caption>'
    return f'<table class="vibrodrill">{caption}{body}</table>'
