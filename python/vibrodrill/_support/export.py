"""The results as pandas and xarray objects: what ``Result.to_pandas``, ``Result.to_xarray`` and
``SweepResult.to_xarray`` build (pandas and xarray are optional: loaded here, through :func:`optional_import`).

Attributes come from the result's ``settings`` (plus the parameters as JSON and the package version), reduced to
what netCDF can hold (strings and numbers: None is left out, a bool becomes 0/1, anything else its JSON text), so
``to_xarray(...).to_netcdf(path)`` writes without a conversion step.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping
from typing import Any

import numpy as np

from .._version import __version__
from .jsonio import jsonable
from .optional import optional_import

#: Units of the sample columns of a ``Result`` (eq 2's variables, relative to the drive but ``x_abs``).
RESULT_UNITS = {
    "x1": "m", "x2": "m", "v1": "m/s", "v2": "m/s", "x_abs": "m", "bit_velocity": "m/s",
    "friction": "N", "contact_force": "N", "mode": "", "contact": "",
}


def netcdf_attrs(settings: Mapping[str, Any], params: Any = None) -> dict[str, Any]:
    """``settings`` as attributes netCDF can store, with ``params`` (a dataclass) as one JSON string."""
    attrs: dict[str, Any] = {}
    for k, v in settings.items():
        if v is None:
            continue
        if isinstance(v, (bool, np.bool_)):
            attrs[k] = int(v)
        elif isinstance(v, (int, float, str, np.integer, np.floating)):
            attrs[k] = v.item() if isinstance(v, np.generic) else v
        elif dataclasses.is_dataclass(v) and not isinstance(v, type):
            attrs[k] = json.dumps(jsonable(dataclasses.asdict(v)))
        else:
            attrs[k] = json.dumps(jsonable(v))
    if params is not None:
        attrs["params"] = json.dumps(jsonable(dataclasses.asdict(params)))
    attrs["vibrodrill_version"] = __version__
    return attrs


def result_columns(r: Any) -> dict[str, np.ndarray]:
    """The per-sample columns of a ``Result``: state, forces, mode, contact, and the energy columns if any."""
    cols = {name: np.asarray(getattr(r, name)) for name in RESULT_UNITS}
    for name, v in (r.energy or {}).items():
        cols[f"energy_{name}"] = np.asarray(v)
    return cols


def result_to_pandas(r: Any) -> Any:
    """A ``pandas.DataFrame`` indexed by ``t`` [s], one column per sample quantity (units in ``df.attrs``)."""
    pd = optional_import("pandas", "Result.to_pandas")
    df = pd.DataFrame(result_columns(r), index=pd.Index(np.asarray(r.t), name="t"))
    df.attrs["units"] = {**RESULT_UNITS, **{c: "J" for c in df.columns if c.startswith("energy_")}}
    return df


def result_to_xarray(r: Any) -> Any:
    """An ``xarray.Dataset`` over the dimension ``t`` [s] (samples) and ``event`` (the event log)."""
    xr = optional_import("xarray", "Result.to_xarray")
    data: dict[str, Any] = {
        name: ("t", v, {"units": "J" if name.startswith("energy_") else RESULT_UNITS[name]})
        for name, v in result_columns(r).items()
    }
    ev = r.events
    data.update({
        "event_t": ("event", np.asarray(ev.t), {"units": "s"}),
        "event_kind": ("event", np.asarray(ev.kind).astype(str)),
        "event_state": (("event", "state"), np.asarray(ev.state).reshape(-1, 4), {"units": "m, m, m/s, m/s"}),
        "event_mode": ("event", np.asarray(ev.mode)),
        "event_contact": ("event", np.asarray(ev.contact)),
    })
    coords = {"t": ("t", np.asarray(r.t), {"units": "s"}), "state": ["x1", "x2", "v1", "v2"]}
    return xr.Dataset(data, coords=coords, attrs=netcdf_attrs(r.settings, r.params))


def sweep_to_xarray(s: Any) -> Any:
    """An ``xarray.Dataset`` of a sweep's table: a grid sweep over its axes as dimensions (coordinates the grid's
    values), a sweep of explicit points over the dimension ``point`` (the axes as coordinates along it)."""
    xr = optional_import("xarray", "SweepResult.to_xarray")
    metrics = [k for k in s.table if k not in s.axes]
    attrs = netcdf_attrs({k: v for k, v in s.settings.items() if k != "base_params"}, s.settings.get("base_params"))
    attrs["wall_time"] = float(s.wall_time)
    attrs["interrupted"] = int(s.interrupted)
    if s.shape is None:
        along = {a: ("point", np.asarray(s.table[a])) for a in s.axes}
        data = {k: ("point", np.asarray(s.table[k])) for k in metrics}
        return xr.Dataset(data, coords={"point": np.arange(len(s)), **along}, attrs=attrs)
    coords: dict[str, Any] = {}
    for k, a in enumerate(s.axes):
        grid = np.asarray(s.as_grid(a))
        coords[a] = np.moveaxis(grid, k, 0).reshape(grid.shape[k], -1)[:, 0]
    data = {k: (s.axes, np.asarray(s.as_grid(k))) for k in metrics}
    return xr.Dataset(data, coords=coords, attrs=attrs)
