"""The studies name their arguments alike: the base scene is ``params``, the values per axis ``resolution``; the
names they had before keep working for one release with a DeprecationWarning."""

import inspect

import numpy as np
import pytest

import vibrodrill as vd

STUDIES = {"sweep": vd.sweep, "atlas": vd.atlas, "basins": vd.basins, "boundaries": vd.boundaries,
           "design": vd.design}
GRIDDED = ("atlas", "basins", "boundaries", "design")


@pytest.mark.parametrize("name", sorted(STUDIES))
def test_every_study_takes_its_base_scene_first_as_params(name):
    assert next(iter(inspect.signature(STUDIES[name]).parameters)) == "params"


@pytest.mark.parametrize("name", GRIDDED)
def test_every_gridded_study_counts_its_values_per_axis_as_resolution(name):
    parameters = inspect.signature(STUDIES[name]).parameters
    assert "resolution" in parameters and not {"n", "seeds"} & set(parameters)


def test_an_old_name_warns_and_gives_the_same_table_as_the_new_one():
    """Cross-check: sweep(base_params=p) is sweep(params=p), bit for bit, with a DeprecationWarning naming both."""
    grid = {"m2": [100.0, 150.0]}
    new = vd.sweep(params=vd.Params(impact=False), grid=grid, t_end=2.0, progress=False, workers=1)
    with pytest.warns(DeprecationWarning, match="'base_params' is now 'params'"):
        old = vd.sweep(base_params=vd.Params(impact=False), grid=grid, t_end=2.0, progress=False, workers=1)
    for column in ("frequency", "regime", "striker_velocity_swing"):
        assert np.array_equal(np.asarray(old.column(column)), np.asarray(new.column(column)))


def test_an_old_and_a_new_name_together_are_a_type_error_before_any_work():
    with pytest.raises(TypeError, match="got both 'seeds' and its new name 'resolution'"):
        vd.boundaries(vd.Params(), {"beta": (0.3, 0.4), "frequency_ratio": (0.7, 0.8)}, seeds=3, resolution=3)


def test_the_atlas_passes_boundaries_options_by_their_old_names_too():
    """boundary_options={"seeds": n} is boundaries' old name for resolution: renamed with a DeprecationWarning, then
    checked before any work (a resolution of 1 is refused under its new name)."""
    box = {"beta": (0.3, 0.4), "frequency_ratio": (0.7, 0.8)}
    warned = pytest.warns(DeprecationWarning, match=r"boundary_options\['seeds'\] is now boundary_options\[")
    refused = pytest.raises(ValueError, match=r"^boundary_options\['resolution'\] = 1 is out of range")
    with warned, refused:
        vd.atlas(vd.Params(), axes=box, resolution=2, boundary_options={"seeds": 1}, progress=False)
    with pytest.raises(TypeError, match="both 'seeds' and its new name 'resolution'"):
        vd.atlas(vd.Params(), axes=box, resolution=2, boundary_options={"seeds": 3, "resolution": 3}, progress=False)
