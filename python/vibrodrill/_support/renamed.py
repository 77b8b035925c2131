"""Keyword arguments renamed on purpose: the old name keeps working for one release, with a DeprecationWarning.

The studies name their arguments alike: the base scene is ``params`` and the values per axis ``resolution``,
across :func:`vibrodrill.sweep`, :func:`vibrodrill.atlas`, :func:`vibrodrill.basins`, :func:`vibrodrill.boundaries`
and :func:`vibrodrill.design`. A call written with an old name (``base_params=``, ``base=``, ``seeds=``, ``n=``)
still runs and is told the new one.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable, Iterable, Mapping
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

#: The release in which the old names stop being accepted.
REMOVED_IN = "0.4"


def _rename(names: dict[str, Any], old_to_new: Mapping[str, str], both: str, now: str, stacklevel: int) -> None:
    """Move each ``old`` key of ``names`` to its ``new`` one, in place, with a DeprecationWarning; ``both`` and
    ``now`` are the messages' heads, formatted with ``old`` and ``new``. Both names given is a TypeError."""
    for old, new in old_to_new.items():
        if old in names:
            if new in names:
                raise TypeError(f"{both.format(old=repr(old), new=repr(new))} and its new name {new!r}: pass {new!r}")
            warnings.warn(f"{now.format(old=repr(old), new=repr(new))}; {old!r} will be refused from vibrodrill "
                          f"{REMOVED_IN}", DeprecationWarning, stacklevel=stacklevel + 1)
            names[new] = names.pop(old)


def renamed_arguments(**old_to_new: str) -> Callable[[F], F]:
    """Accept each ``old`` keyword of the decorated function as ``new``, warning once per call that names it.

    Passing both names is a ``TypeError`` (as Python's own for a repeated argument). The signature that
    :func:`inspect.signature` reports is the new one (``functools.wraps`` keeps ``__wrapped__``).
    """

    def decorate(fn: F) -> F:
        @functools.wraps(fn)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            _rename(kwargs, old_to_new, f"{fn.__name__}() got both {{old}}",
                    f"{fn.__name__}(): the argument {{old}} is now {{new}}", stacklevel=2)
            return fn(*args, **kwargs)

        wrapper.__renamed__ = dict(old_to_new)  # type: ignore[attr-defined]  # for options passed on by name
        return wrapper  # type: ignore[return-value]

    return decorate


def renamed_keys(fn: Callable[..., Any], where: str, options: dict[str, Any], only: Iterable[str]) -> dict[str, Any]:
    """``options`` meant for ``fn`` (a dict passed on to it by name, e.g. the atlas's ``boundary_options``) with the
    old names of ``fn``'s renamed arguments replaced by the new ones, warning as a direct call would; only the
    arguments named in ``only`` (those the caller lets the dict set: an old name of one it sets itself stays, to
    be refused by name)."""
    out = dict(options)
    allowed = set(only)
    renames = {old: new for old, new in getattr(fn, "__renamed__", {}).items() if new in allowed}
    _rename(out, renames, f"{where} has both {{old}}", f"{where}[{{old}}] is now {where}[{{new}}]", stacklevel=3)
    return out
