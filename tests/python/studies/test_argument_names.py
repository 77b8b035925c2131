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
