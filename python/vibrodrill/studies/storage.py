"""Save a result to one file and load it back: ``vd.save(obj, path)`` and ``vd.load(path)``.

The file is a numpy ``.npz`` archive: every array of the result is one member, stored as it is (dtype and shape
kept), and the rest (numbers, strings, the nesting of dataclasses, dicts, tuples and lists) is one JSON
document in the member ``__vibrodrill__.json``. Nothing is pickled: loading reads arrays and JSON
(``allow_pickle=False``) and builds only the package's own result types, named by their public name (``Result``,
``SweepResult``, ``Params``, ...), so a file from elsewhere can give wrong numbers but cannot run code.
"""

from __future__ import annotations

import dataclasses
import json
import math
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from .._version import __version__
from ..analysis.linear import NaturalFrequencies
from ..analysis.measures import Impacts, Summary
from ..core.options import SolverOptions
from ..core.params import Params
from ..core.simulation import Events, Result
from .atlas import Atlas
from .basins import Attractor, Basins
from .boundaries import BoundaryCurve
from .design import Design
from .lyapunov import LyapunovSpectrum
from .orbits import BifurcationPoint, Branch, PeriodicOrbit
from .sweep import SweepResult

#: The JSON member of the archive.
_META = "__vibrodrill__.json"
#: Bumped when the layout changes in a way an older ``load`` cannot read.
FORMAT = 1
#: The types a file may name, by their public name (``vd.Result``, ...): the package's result types and what
#: they hold. Nothing else is ever built by :func:`load`.
TYPES: tuple[type, ...] = (
    Atlas, Attractor, Basins, BifurcationPoint, BoundaryCurve, Branch, Design, Events, Impacts, LyapunovSpectrum,
    NaturalFrequencies, Params, PeriodicOrbit, Result, SolverOptions, Summary, SweepResult,
)


def _types() -> dict[str, type]:
    return {t.__name__: t for t in TYPES}


def save(obj: Any, path: str | Path) -> Path:
    """Write a result (``Result``, ``Summary``, ``SweepResult``, ``PeriodicOrbit``, ``Branch``, ``Basins``,
    ``Atlas``, ``Params``, ...) to ``path`` as a ``.npz`` archive (the suffix is added when missing).

    Parameters
    ----------
    obj : a result type of the package
        Any of the package's public dataclasses; what it holds must be arrays, numbers, strings, None, or
        dicts, tuples and lists of them and of other public dataclasses.
    path : str or Path
        The file to write; its folder is created if missing.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    TypeError
        For an object (or a part of it) that has no saved form, naming where it sits.

    Examples
    --------
    >>> import tempfile, pathlib, vibrodrill as vd
    >>> r = vd.simulate(vd.Params(), t_end=0.5)
    >>> path = vd.save(r, pathlib.Path(tempfile.mkdtemp()) / "run")
    >>> back = vd.load(path)
    >>> path.name, bool((back.y == r.y).all()), back.settings["method"]
    ('run.npz', True, 'verner')
    """
    known = _types()
    arrays: dict[str, np.ndarray] = {}
    tree = _encode(obj, "obj", arrays, known)
    p = Path(path)
    if p.suffix != ".npz":
        p = p.with_name(p.name + ".npz")
    p.parent.mkdir(parents=True, exist_ok=True)
    meta = json.dumps({"format": FORMAT, "vibrodrill": __version__, "tree": tree}, allow_nan=False)
    with zipfile.ZipFile(p, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name, a in arrays.items():
            with zf.open(f"{name}.npy", "w") as fh:
                np.lib.format.write_array(fh, np.ascontiguousarray(a), allow_pickle=False)
        zf.writestr(_META, meta)
    return p


def load(path: str | Path) -> Any:
    """Read back what :func:`save` wrote: the same type, with equal fields (arrays read-only, as made).

    Raises
    ------
    ValueError
        For a file that is not one :func:`save` wrote, or that names a type this version does not have.
    """
    p = Path(path)
    with np.load(p, allow_pickle=False) as npz, zipfile.ZipFile(p) as zf:
        if _META not in zf.namelist():
            raise ValueError(f"path = {str(path)!r} is out of range: not a file written by vibrodrill.save")
        meta = json.loads(zf.read(_META))
        if meta.get("format") != FORMAT:
            raise ValueError(f"path = {str(path)!r} is out of range: format {meta.get('format')!r}, this version "
                             f"reads format {FORMAT}")
        arrays = {k: npz[k] for k in npz.files if k != _META}
    return _decode(meta["tree"], arrays, _types(), str(path))


def _encode(v: Any, where: str, arrays: dict[str, np.ndarray], known: dict[str, type]) -> Any:
    if isinstance(v, np.ndarray):
        if v.dtype == object:
            raise TypeError(f"{where}: an object array has no saved form")
        key = f"a{len(arrays)}"
        arrays[key] = v
        return {"$array": key}
    if isinstance(v, np.generic):
        return {"$scalar": v.dtype.str, "value": _encode(v.item(), where, arrays, known)}
    if v is None or isinstance(v, (bool, int, str)):
        return v
    if isinstance(v, float):
        return v if math.isfinite(v) else {"$float": repr(v)}
    if isinstance(v, complex):
        return {"$complex": [_encode(v.real, where, arrays, known), _encode(v.imag, where, arrays, known)]}
    if isinstance(v, tuple):
        return {"$tuple": [_encode(x, f"{where}[{i}]", arrays, known) for i, x in enumerate(v)]}
    if isinstance(v, list):
        return [_encode(x, f"{where}[{i}]", arrays, known) for i, x in enumerate(v)]
    if isinstance(v, dict):
        if not all(isinstance(k, str) for k in v):
            raise TypeError(f"{where}: a dict with keys other than strings has no saved form")
        return {"$dict": {k: _encode(x, f"{where}[{k!r}]", arrays, known) for k, x in v.items()}}
    name = type(v).__name__
    if dataclasses.is_dataclass(v) and known.get(name) is type(v):
        fields = {f.name: _encode(getattr(v, f.name), f"{where}.{f.name}", arrays, known)
                  for f in dataclasses.fields(v) if f.init and f.compare}
        return {"$type": name, "fields": fields}
    raise TypeError(f"{where}: a {name} has no saved form (only arrays, numbers, strings, None, dicts, tuples, lists "
                    "and the package's public result types)")


def _decode(v: Any, arrays: dict[str, np.ndarray], known: dict[str, type], path: str) -> Any:
    if isinstance(v, list):
        return [_decode(x, arrays, known, path) for x in v]
    if not isinstance(v, dict):
        return v
    if "$array" in v:
        return arrays[v["$array"]]
    if "$scalar" in v:
        return np.dtype(v["$scalar"]).type(_decode(v["value"], arrays, known, path))
    if "$float" in v:
        return float(v["$float"])
    if "$complex" in v:
        re, im = (_decode(x, arrays, known, path) for x in v["$complex"])
        return complex(re, im)
    if "$tuple" in v:
        return tuple(_decode(x, arrays, known, path) for x in v["$tuple"])
    if "$dict" in v:
        return {k: _decode(x, arrays, known, path) for k, x in v["$dict"].items()}
    if "$type" in v:
        cls = known.get(v["$type"])
        if cls is None:
            raise ValueError(f"path = {path!r} is out of range: it holds a {v['$type']!r}, which this version of "
                             f"vibrodrill does not have")
        return cls(**{k: _decode(x, arrays, known, path) for k, x in v["fields"].items()})
    raise ValueError(f"path = {path!r} is out of range: an entry of unknown form {sorted(v)}")
