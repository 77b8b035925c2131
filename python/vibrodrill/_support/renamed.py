"""Keyword arguments renamed on purpose: the old name keeps working for one release, with a DeprecationWarning.

The studies name their arguments alike: the base scene is ``params`` and the values per axis ``resolution``,
across :func:`vibrodrill.sweep`, :func:`vibrodrill.atlas`, :func:`vibrodrill.basins`, :func:`vibrodrill.boundaries`
and :func:`vibrodrill.design`. A call written with an old name (``base_params=``, ``base=``, ``seeds=``, ``n=``)
still runs and is told the new one.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable, Iterable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

#: The release in which the old names stop being accepted.
REMOVED_IN = "0.4"


def renamed_arguments(**old_to_new: str) -> Callable[[F], F]:
    """Accept each ``old`` keyword of the decorated function as ``new``, warning once per call that names it.

    Passing both names is a ``TypeError`` (as Python's own for a repeated argument). The signature that
    :func:`inspect.signature` reports is the new one (``functools.wraps`` keeps ``__wrapped__``).
    """

    def decorate(fn: F) -> F:
        @functools.wraps(fn)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            for old, new in old_to_new.items():
                if old in kwargs:
                    if new in kwargs:
                        raise TypeError(f"{fn.__name__}() got both {old!r} and its new name {new!r}: pass {new!r}")
                    warnings.warn(
                        f"{fn.__name__}(): the argument {old!r} is now {new!r}; {old!r} will be refused from "
                        f"vibrodrill {REMOVED_IN}",
                        DeprecationWarning,
                        stacklevel=2,
                    )
                    kwargs[new] = kwargs.pop(old)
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
    for old, new in getattr(fn, "__renamed__", {}).items():
        if old in out and new in allowed:
            if new in out:
                raise TypeError(f"{where} has both {old!r} and its new name {new!r}: pass {new!r}")
            warnings.warn(f"{where}[{old!r}] is now {where}[{new!r}]; {old!r} will be refused from vibrodrill "
                          f"{REMOVED_IN}", DeprecationWarning, stacklevel=3)
            out[new] = out.pop(old)
    return out
