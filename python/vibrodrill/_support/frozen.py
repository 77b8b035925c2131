"""Read-only arrays for the frozen result types (``SweepResult``, ``PeriodicOrbit``, ``Branch``, ``Impacts``...).

``@dataclass(frozen=True)`` stops the rebinding of a field, not a write into an array it holds; and numpy hands
back every array writable after ``pickle`` or ``copy.deepcopy``. :class:`ReadOnlyArrays` makes each array a
field holds (also inside dicts, tuples and lists) a read-only view when the object is made, and again when it is
unpickled or deep-copied, so a result that came back from a process pool or a dask worker is as frozen as one
made here.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

#: Immutable types ``readonly`` passes through without a look (numpy scalars are immutable too).
_SCALARS = frozenset({bool, int, float, str, type(None), np.float64, np.int64, np.bool_})


def readonly(value: Any) -> Any:
    """``value`` with every ndarray in it, also inside dicts, tuples and lists, a read-only view.

    A view rather than the array itself so that an array the caller passed in keeps its own flags; an array
    that is read-only already is kept as it is.
    """
    if type(value) in _SCALARS:  # most of what a settings or stats dict holds: nothing to do
        return value
    if isinstance(value, np.ndarray):
        if not value.flags.writeable:
            return value
        view = value.view()
        view.flags.writeable = False
        return view
    if type(value) is dict:
        return {k: v if type(v) in _SCALARS else readonly(v) for k, v in value.items()}
    if type(value) is tuple:
        return tuple(readonly(v) for v in value)
    if type(value) is list:
        return [readonly(v) for v in value]
    return value


class ReadOnlyArrays:
    """Mixin of a frozen dataclass whose array fields must stay read-only, through pickling and deep copies."""

    def __post_init__(self) -> None:
        freeze(self)

    def __setstate__(self, state: dict[str, Any]) -> None:
        # pickle and copy.deepcopy restore the fields through here, with writable arrays
        self.__dict__.update(state)
        freeze(self)


def freeze(obj: Any) -> None:
    """Make every array a frozen dataclass holds a read-only view (for a type that pickles through its constructor,
    as ``Result`` does, calling this from ``__post_init__`` is all it needs)."""
    for name in _field_names(type(obj)):
        object.__setattr__(obj, name, readonly(getattr(obj, name)))


def _field_names(cls: type) -> tuple[str, ...]:
    """The field names of a dataclass type, looked up once (``dataclasses.fields`` walks the class at every call)."""
    names = _FIELD_NAMES.get(cls)
    if names is None:
        names = _FIELD_NAMES[cls] = tuple(f.name for f in dataclasses.fields(cls))
    return names


_FIELD_NAMES: dict[type, tuple[str, ...]] = {}
