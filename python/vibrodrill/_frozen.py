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


def readonly(value: Any) -> Any:
    """``value`` with every ndarray in it, also inside dicts, tuples and lists, a read-only view.

    A view rather than the array itself so that an array the caller passed in keeps its own flags; an array
    that is read-only already is kept as it is.
    """
    if isinstance(value, np.ndarray):
        if not value.flags.writeable:
            return value
        view = value.view()
        view.flags.writeable = False
        return view
    if type(value) is dict:
        return {k: readonly(v) for k, v in value.items()}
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
    for f in dataclasses.fields(obj):
        object.__setattr__(obj, f.name, readonly(getattr(obj, f.name)))
