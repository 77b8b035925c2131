"""Behaviour of the caches that cut the fixed cost of one ``simulate`` call (docs/performance.md, section 9).

``SolverOptions.resolve`` (the eigenvalues of ``method="auto"``) and ``SolverOptions.replace`` (the strict
conversion of the shortcuts) are cached on their frozen inputs. These tests check that a cached answer is only
ever handed to the very same question: a different scene gets its own method, a value the strict conversion
refuses is refused every time, and nothing mutable is shared between two results.
"""

from __future__ import annotations

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill._support.frozen import readonly
from vibrodrill.core.options import SolverOptions, choose_method

#: Stiff by the eigenvalue rule of choose_method: a dashpot of 1e6 N s/m (test_hardening's extreme grid).
STIFF = vd.Params(c2=1e6)


def test_auto_choice_follows_the_scene_when_scenes_alternate() -> None:
    """Invariant: the cached method of a scene is the one choose_method computes for it, whatever was asked before."""
    assert choose_method(STIFF)[0] == "bdf" and choose_method(vd.Params())[0] == "verner"
    for _ in range(3):
        for p, method in ((vd.Params(), "verner"), (STIFF, "bdf"), (vd.Params(gap=0.02), "verner")):
            o, why = SolverOptions().resolve(p)
            assert (o.method, why) == choose_method(p)
            r = vd.simulate(p, t_end=1e-3, t_eval=[])
            assert r.settings["method"] == method
            assert r.settings["method_choice"] == choose_method(p)[1]


def test_auto_choice_follows_rtol_for_the_same_scene() -> None:
    """Invariant: rtol is part of the question (Verner below 1e-5, Dormand-Prince at and above it)."""
    p = vd.Params()
    assert SolverOptions(rtol=1e-8).resolve(p)[0].method == "verner"
    assert SolverOptions(rtol=1e-5).resolve(p)[0].method == "dopri5"
    assert SolverOptions(rtol=1e-8).resolve(p)[0].method == "verner"


def test_refused_values_are_refused_on_every_call() -> None:
    """Strict conversion survives the cache: True and 1 are equal keys to a dict, not to the shortcut cache."""
    base = SolverOptions()
    assert base.replace(energy=True).energy is True
    for _ in range(2):
        with pytest.raises(TypeError, match="energy = 1 has type int"):
            base.replace(energy=1)
    assert base.replace(max_events=5).max_events == 5
    assert base.replace(max_events=5.0).max_events == 5  # an integral float, converted as before
    for _ in range(2):
        with pytest.raises(ValueError, match=r"rtol = 0\.1 is out of range"):
            vd.simulate(vd.Params(), t_end=1e-3, t_eval=[], rtol=0.1)


def test_negative_zero_is_its_own_change() -> None:
    """0.0 and -0.0 compare equal, but the options keep the sign that was given."""
    base = SolverOptions()
    assert np.signbit(base.replace(atol=0.0).atol) == np.False_
    assert np.signbit(base.replace(atol=-0.0).atol) == np.True_


def test_two_runs_share_no_mutable_state() -> None:
    """Each result has its own settings and stats dicts, although the options and the choice come from a cache."""
    a = vd.simulate(vd.Params(), t_end=1e-3, t_eval=[])
    b = vd.simulate(vd.Params(), t_end=1e-3, t_eval=[])
    assert a.settings is not b.settings and a.stats is not b.stats
    a.settings["method"] = "changed"
    assert b.settings["method"] == "verner"
    assert vd.simulate(vd.Params(), t_end=1e-3, t_eval=[]).settings["method"] == "verner"


def test_readonly_copies_containers_and_freezes_arrays_inside() -> None:
    """The scalar fast path of readonly: a dict is still a copy, and an array in it becomes read-only."""
    d = {"x": 1.0, "n": 3, "a": np.zeros(2), "s": "text"}
    out = readonly(d)
    assert out is not d and out["x"] == 1.0 and out["s"] == "text"
    assert not out["a"].flags.writeable and d["a"].flags.writeable


def test_the_shared_core_struct_is_the_params_own() -> None:
    """Invariant: a run reads the struct of its own Params; a copy, a pickle or a replace carries or makes its own,
    and a struct from ``to_core`` is the caller's to change without touching later runs."""
    import copy
    import pickle

    p = vd.Params(gap=0.0)  # a blow at once, which a gap of 0.5 m has not
    ref = vd.simulate(p, t_end=0.5, t_eval=[])
    assert "contact_on" in ref.events.kind
    mine = p.to_core()
    mine.gap = 0.5
    for q in (p, copy.copy(p), copy.deepcopy(p), pickle.loads(pickle.dumps(p))):
        r = vd.simulate(q, t_end=0.5, t_eval=[])
        assert np.array_equal(r.events.t, ref.events.t) and np.array_equal(r.y_end, ref.y_end)
    wide = vd.simulate(p.replace(gap=0.5), t_end=0.5, t_eval=[])
    assert wide.params.gap == 0.5 and not np.array_equal(wide.y_end, ref.y_end)
    assert "_core" not in pickle.loads(pickle.dumps(p)).__getstate__()
