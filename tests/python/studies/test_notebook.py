"""Results at home in a notebook: short reprs and HTML tables for every result type (no array dumps, numpy
scalars as plain numbers), counts as ints, pandas and xarray exports that hold the very arrays of the result, and
``vd.save`` / ``vd.load`` round trips through one npz file without pickle."""

from __future__ import annotations

import dataclasses
import math
import zipfile

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill._support import optional
from vibrodrill.analysis.grid import box_numbers
from vibrodrill.studies.atlas import Atlas
from vibrodrill.studies.basins import Attractor, Basins

SLIP_CYCLE = vd.Params(gap=0.01, c0=60000.0)  # a stable period-1 vibro-impact cycle (the orbit tests' scene)


@pytest.fixture(scope="module")
def run() -> vd.Result:
    return vd.simulate(vd.Params(m2=75.0), t_end=2.0, energy=True)


@pytest.fixture(scope="module")
def grid_sweep() -> vd.SweepResult:
    return vd.sweep(vd.Params(), grid={"v_cr": [1.5, 2.0], "gap": [0.02, 0.03, 0.04]}, t_end=2.0, progress=False)


@pytest.fixture(scope="module")
def branch() -> vd.Branch:
    return vd.continue_orbit(SLIP_CYCLE, "gap", [0.01, 0.0105], progress=False)


def _fake_atlas(sw: vd.SweepResult) -> Atlas:
    """An atlas built from a real sweep's grid, with a stable region given by hand (the display's input)."""
    x, y = np.array([1.5, 2.0]), np.array([0.02, 0.03, 0.04])
    stable = np.array([[True, False, False], [False, False, False]])
    box = {"v_cr": (1.4, 1.6), "gap": (0.015, 0.025)}
    return Atlas(("v_cr", "gap"), (x, y), sw, sw.as_grid("regime"), stable, None, (), box,
                 box_numbers(x, y, stable, (box["v_cr"], box["gap"])), False, {}, 0.5)


def _fake_basins() -> Basins:
    labels = np.array([[0, 0], [1, 0]])
    attractors = (Attractor(0, "periodic_vibro_impact", 1, "contact", np.zeros((1, 3)), 0.75, 3, np.zeros(4)),
                  Attractor(1, "chaotic", 0, "none", np.zeros((0, 0)), 0.25, 1, np.zeros(4)))
    return Basins(vd.Params(), ("x1", "v1"), (np.array([0.0, 0.01]), np.array([0.0, 0.1])), np.zeros(4), labels,
                  np.array([["a", "a"], ["b", "a"]]), np.full((2, 2), ""), attractors, False, {}, 1.0)


def _every_result(run, grid_sweep, branch):
    orbit = next(o for o in branch.orbits if o is not None)
    spectrum = vd.lyapunov_exponents(SLIP_CYCLE, 2.0, y0=orbit.state, t_transient=0.0)
    return [run, vd.summarize(run), grid_sweep, orbit, branch, _fake_atlas(grid_sweep), _fake_basins(),
            run.events, vd.impacts(run), vd.natural_frequencies(), spectrum]


def test_reprs_are_one_short_line_without_array_dumps_or_numpy_scalar_spellings(run, grid_sweep, branch):
    for obj in _every_result(run, grid_sweep, branch):
        text = repr(obj)
        assert "\n" not in text and len(text) < 600, (type(obj).__name__, text)
        assert "array(" not in text and "np.float64" not in text and "np.int64" not in text, text
    assert "2001 at t = 0 to 2 s" in repr(run) and "params=Params(m2=75)" in repr(run)


def test_summary_repr_shows_t_from_as_a_plain_number(run):
    s = vd.summarize(run)
    assert f"t_from={float(s.t_from):g}" in repr(s)


def test_every_result_type_has_a_small_escaped_html_table(run, grid_sweep, branch):
    for obj in _every_result(run, grid_sweep, branch):
        html = obj._repr_html_()
        name = type(obj).__name__
        assert html.startswith('<table class="vibrodrill">') and f"<b>{name}</b>" in html, name
        assert len(html) < 6000 and "<tr>" in html and "'" not in html.replace("&#x27;", ""), name


def test_atlas_and_box_counts_are_ints():
    """The counts of box_numbers (cells, stable cells, box cells) are ints, the shares and distances floats."""
    n = box_numbers(np.array([0.3, 0.4]), np.array([0.7, 0.8]), np.array([[True, False], [False, False]]),
                    ((0.25, 0.45), (0.65, 0.85)))
    for key in ("stable_cells", "cells", "box_cells", "box_cells_stable"):
        assert type(n[key]) is int, key
    assert (n["stable_cells"], n["cells"], n["box_cells"]) == (1, 4, 4)
    assert type(n["box_share_stable"]) is float


def test_result_to_pandas_holds_the_result_arrays_indexed_by_time(run):
    pytest.importorskip("pandas")
    df = run.to_pandas()
    assert df.index.name == "t" and np.array_equal(df.index.to_numpy(), run.t)
    for name in ("x1", "x2", "v1", "v2", "x_abs", "bit_velocity", "friction", "contact_force", "mode", "contact"):
        assert np.array_equal(df[name].to_numpy(), np.asarray(getattr(run, name))), name
    assert "energy_residual" in df.columns and df.attrs["units"]["x1"] == "m"


def test_result_to_xarray_writes_and_reads_netcdf_with_the_same_samples_and_settings(run, tmp_path):
    pytest.importorskip("xarray")
    import xarray as xr

    ds = run.to_xarray()
    assert ds.sizes["t"] == run.t.size and ds.attrs["method"] == run.settings["method"]
    path = tmp_path / "run.nc"
    ds.to_netcdf(path)
    with xr.open_dataset(path) as back:
        assert np.array_equal(back["x1"].to_numpy(), run.x1) and back["v1"].attrs["units"] == "m/s"
        assert back.attrs["rtol"] == run.settings["rtol"] and '"m2": 75.0' in back.attrs["params"]


def test_sweep_to_xarray_puts_the_grid_axes_as_dimensions(grid_sweep):
    pytest.importorskip("xarray")
    ds = grid_sweep.to_xarray()
    assert ds["frequency"].dims == ("v_cr", "gap")
    assert list(ds["gap"].to_numpy()) == [0.02, 0.03, 0.04] and list(ds["v_cr"].to_numpy()) == [1.5, 2.0]
    for i in range(len(grid_sweep)):  # each cell holds the table's row of its axis values
        v, g = grid_sweep.table["v_cr"][i], grid_sweep.table["gap"][i]
        cell, row = ds["frequency"].sel(v_cr=v, gap=g).item(), grid_sweep.table["frequency"][i]
        assert cell == row or (math.isnan(cell) and math.isnan(row))
    assert ds.attrs["t_end"] == 2.0 and ds.attrs["hold"] == "k2"


def test_a_missing_xarray_is_an_import_error_naming_the_extra(run, monkeypatch):
    real = optional.importlib.import_module

    def refuse(name: str, *a: object):
        if name.split(".")[0] == "xarray":
            raise ImportError("no xarray here")
        return real(name, *a)

    monkeypatch.setattr(optional.importlib, "import_module", refuse)
    with pytest.raises(ImportError, match=r"Result.to_xarray needs xarray.*pip install 'vibrodrill\[xarray\]'"):
        run.to_xarray()


def _same(a, b) -> bool:
    """Equal fields, NaN equal to NaN, arrays by value and dtype, nested dataclasses field by field."""
    if dataclasses.is_dataclass(a):
        return type(a) is type(b) and all(_same(getattr(a, f.name), getattr(b, f.name))
                                          for f in dataclasses.fields(a) if f.compare)
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.dtype == b.dtype and np.array_equal(a, b, equal_nan=a.dtype.kind in "fc")
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return type(a) is type(b) and len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and math.isnan(a):
        return isinstance(b, float) and math.isnan(b)
    return type(a) is type(b) and a == b


def test_save_and_load_round_trip_every_result_type(run, grid_sweep, branch, tmp_path):
    for k, obj in enumerate(_every_result(run, grid_sweep, branch)):
        path = vd.save(obj, tmp_path / f"obj{k}")
        back = vd.load(path)
        assert path.suffix == ".npz" and _same(obj, back), type(obj).__name__
    back = vd.load(tmp_path / "obj0.npz")
    assert not back.y.flags.writeable  # as frozen as the result it was


def test_a_saved_file_holds_no_pickle_and_loads_with_pickle_refused(run, tmp_path):
    path = vd.save(run, tmp_path / "r.npz")
    with zipfile.ZipFile(path) as zf:
        names = zf.namelist()
    assert "__vibrodrill__.json" in names and all(n.endswith(".npy") or n.endswith(".json") for n in names)
    with np.load(path, allow_pickle=False) as npz:  # would raise on an object array
        assert all(npz[k].dtype != object for k in npz.files if k.startswith("a"))


def test_save_refuses_an_object_it_cannot_store_naming_where_it_is(run, tmp_path):
    odd = dataclasses.replace(run, settings={**run.settings, "f": lambda: None})
    with pytest.raises(TypeError, match=r"^obj\.settings\['f'\]: a function has no saved form"):
        vd.save(odd, tmp_path / "odd")
    assert not (tmp_path / "odd.npz").exists()


def test_load_refuses_a_file_save_did_not_write(tmp_path):
    other = tmp_path / "other.npz"
    np.savez(other, a=np.arange(3))
    with pytest.raises(ValueError, match=r"not a file written by vibrodrill\.save"):
        vd.load(other)
