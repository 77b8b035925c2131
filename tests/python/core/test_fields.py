"""The C++/Python boundary: one field table per struct, strict conversion, one validation layer, one options object."""

import ast
import dataclasses
import importlib.metadata
import re
from pathlib import Path

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill import _core, _version
from vibrodrill.core import simulation
from vibrodrill.core.options import (
    CORE_ONLY,
    EVENT_LOCATIONS,
    FRICTIONS,
    METHODS,
    SolverOptions,
)
from vibrodrill.core.params import ADDED_FRICTION
from vibrodrill.core.simulation import SolverShortcuts

STUB = Path(_core.__file__).resolve().parent / "_core.pyi"
if not STUB.exists():  # an editable install keeps the stub in the source tree
    STUB = Path(__file__).resolve().parents[3] / "python" / "vibrodrill" / "_core.pyi"


def _stub_members(cls: str) -> list[str]:
    """The attributes and properties a class of _core.pyi declares, in order (methods and ClassVars left out)."""
    tree = ast.parse(STUB.read_text())
    node = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == cls)
    names = []
    for item in node.body:
        if isinstance(item, ast.AnnAssign) and "ClassVar" not in ast.unparse(item.annotation):
            names.append(item.target.id)
        elif isinstance(item, ast.FunctionDef) and any(ast.unparse(d) == "property" for d in item.decorator_list):
            names.append(item.name)
    return names


def _names(core_type) -> list[str]:
    return [f.name for f in core_type.fields()]


def test_python_fields_core_tables_and_stub_do_not_drift_apart():
    # Fact: adding a field to a C++ struct without its Python twin (or the other way round) fails here.
    assert [f.name for f in dataclasses.fields(vd.Params)] == _names(_core.Params)
    assert _stub_members("Params") == _names(_core.Params)
    assert _stub_members("Options") == _names(_core.Options)
    assert _stub_members("LinearAnalysis") == _names(_core.LinearAnalysis)
    solver = [f.name for f in dataclasses.fields(SolverOptions)]
    assert solver == [n for n in _names(_core.Options) if n not in CORE_ONLY]
    shortcuts = {k: getattr(v, "__forward_arg__", v) for k, v in SolverShortcuts.__annotations__.items()}
    assert shortcuts == {f.name: f.type for f in dataclasses.fields(SolverOptions)}  # names and types
    natural = type(vd.natural_frequencies(vd.Params()))
    assert {f.name for f in dataclasses.fields(natural)} == set(_names(_core.LinearAnalysis))
    for name in _names(_core.Params):
        assert f"    {name} :" in vd.Params.__doc__, name  # documented in the numpy-style Parameters section


def test_python_kinds_match_the_core_tables():
    hints = {f.name: f.type for cls in (vd.Params, SolverOptions) for f in dataclasses.fields(cls)}
    expected = {"real": ("float", "float | None"), "count": ("int", "int | None"), "flag": ("bool",)}
    for core_type in (_core.Params, _core.Options):
        for f in core_type.fields():
            if f.name in hints and f.kind in expected:
                assert hints[f.name] in expected[f.kind], (f.name, hints[f.name])


def test_python_names_of_enumerators_cover_the_core_enums_exactly():
    for names, enum in ((ADDED_FRICTION, _core.AddedFriction), (METHODS, _core.Method),
                        (FRICTIONS, _core.Friction), (EVENT_LOCATIONS, _core.EventLocation)):
        assert sorted(v.value for v in names.values()) == sorted(v.value for v in enum.__members__.values())
    choices = {f.name: f.choice for f in _core.Options.fields() if f.kind == "choice"}
    assert choices == {"method": "Method", "friction": "Friction", "event_location": "EventLocation"}


def test_params_defaults_are_the_cores():
    p, c = vd.Params(), _core.Params()
    for f in _core.Params.fields():
        value = getattr(p, f.name)
        assert (ADDED_FRICTION[value] if f.kind == "choice" else value) == getattr(c, f.name), f.name


def test_solver_options_are_frozen_and_their_defaults_equal_the_cores():
    o, c = SolverOptions(), _core.Options()
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.rtol = 1e-6  # type: ignore[misc]
    assert o.method == "auto"  # the one Python default; the core's own default (Bdf) serves C++ callers
    for name in ("rtol", "atol", "max_events", "max_samples", "detect_grazing", "energy", "variational"):
        assert getattr(o, name) == getattr(c, name), name
    # None is the core's 0: "not set" (an unbounded or adaptive step; a step budget scaled with the run)
    assert (o.max_step, o.max_steps, o.epsilon, o.fixed_step) == (None, None, None, None)
    assert (c.max_step, c.max_steps, c.epsilon, c.fixed_step) == (0.0, 0, 0.0, 0.0)
    assert FRICTIONS[o.friction] == c.friction and EVENT_LOCATIONS[o.event_location] == c.event_location
    core = o.replace(method="bdf").to_core()
    for name in CORE_ONLY:
        assert getattr(core, name) == getattr(c, name)


@pytest.mark.parametrize("make", [
    lambda v: vd.Params(m1=v),
    lambda v: SolverOptions(rtol=v),
    lambda v: vd.simulate(t_end=v),
], ids=["Params.m1", "SolverOptions.rtol", "simulate.t_end"])
@pytest.mark.parametrize("value", [True, np.bool_(True), "1.0", None], ids=["bool", "numpy_bool", "str", "None"])
def test_a_real_refuses_bools_strings_and_none(make, value):
    """The one rule: a bool, a str or None where a real is expected is a TypeError naming the argument, the value,
    its type and what it must be."""
    with pytest.raises(TypeError, match=r"= .* has type \w+: must be a real number$"):
        make(value)


@pytest.mark.parametrize("value", [2.7, True, "3", float("inf")])
def test_a_count_refuses_fractions_bools_and_strings(value):
    """The one rule: a float without an integral value, a bool or a str where a count is expected is a TypeError."""
    with pytest.raises(TypeError, match=r"^max_steps = .* has type \w+: must be an integer$"):
        SolverOptions(max_steps=value)


@pytest.mark.parametrize("value", [1, 0, "yes", None])
def test_a_flag_is_a_bool(value):
    """The one rule: anything but a bool where a flag is expected is a TypeError (1 is not True)."""
    with pytest.raises(TypeError, match=r"^energy = .* has type \w+: must be True or False$"):
        SolverOptions(energy=value)


def test_numpy_scalars_are_accepted_and_stored_as_python_types():
    p = vd.Params(m1=np.float32(250.0), k1=np.int64(156250), impact=np.bool_(True))
    assert type(p.m1) is float and type(p.k1) is float and type(p.impact) is bool
    assert p == vd.Params()
    o = SolverOptions(rtol=np.float64(1e-9), max_steps=np.int32(1000), detect_grazing=np.bool_(False))
    assert (type(o.rtol), type(o.max_steps), type(o.detect_grazing)) == (float, int, bool)
    assert SolverOptions(max_steps=2e6).max_steps == 2_000_000  # an integral float is a count
    r = vd.simulate(p, t_end=np.float64(0.5), t_eval=[], rtol=np.float64(1e-8))
    assert r.settings["t_end"] == 0.5


def test_ranges_and_messages_are_the_cores():
    # Fact: Python has no range of its own; the message is the core's table, with the value as Python prints it.
    rtol = next(f for f in _core.Options.fields() if f.name == "rtol")
    with pytest.raises(ValueError) as e:
        SolverOptions(method="bdf", rtol=-1.0).to_core()
    assert str(e.value) == f"rtol = -1.0 is out of range: {rtol.range}"
    assert rtol.range == "must be finite and > 0"
    for v in (-0.1, -1e-05, -1e16, -123.456, -5e-324, float("nan"), -0.0):
        with pytest.raises(ValueError, match="^" + re.escape(f"rtol = {v!r} is out of range")):
            rtol.check(v)
    with pytest.raises(ValueError, match=r"^m1 = 0.0 is out of range: must be finite and > 0$"):
        vd.Params(m1=0.0)
    # A field whose 0 means "not set" in the core (None here) refuses a given 0.
    with pytest.raises(ValueError, match=r"^fixed_step = 0.0 is out of range: must be finite and > 0$"):
        SolverOptions(fixed_step=0.0)
    o = _core.Options()
    o.max_step = -1.0
    with pytest.raises(ValueError, match=r"^max_step = -1.0 is out of range: must be finite and > 0, or 0 \(unbounded"):
        o.validate()


def test_the_field_tables_carry_units_docs_and_ranges():
    m1 = _core.Params.fields()[0]
    assert (m1.name, m1.kind, m1.unit, m1.lower, m1.inclusive, m1.zero_means) == (
        "m1", "real", "kg", 0.0, False, None)
    assert "[kg]" in _core.Params.m1.__doc__ and "> 0" in _core.Params.m1.__doc__
    max_steps = next(f for f in _core.Options.fields() if f.name == "max_steps")
    assert (max_steps.kind, max_steps.lower, max_steps.inclusive) == ("count", 1.0, True)
    assert max_steps.range == "must be >= 1"
    undamped = next(f for f in _core.LinearAnalysis.fields() if f.name == "undamped")
    assert (undamped.size, undamped.unit) == (2, "rad/s")


def test_an_unknown_keyword_is_a_type_error_naming_it_and_the_valid_ones():
    with pytest.raises(TypeError, match=r"'energetic'.*'rtol'"):
        vd.simulate(t_end=0.1, energetic=True)
    with pytest.raises(TypeError, match=r"'order'.*'max_steps'"):
        SolverOptions().replace(order=5)


def test_an_options_object_and_keyword_shortcuts_give_the_same_run():
    p, y0 = vd.Params(gap=0.025), [0.0, -0.06, 0.0, 0.0]
    opts = SolverOptions(method="bdf", rtol=1e-9, atol=1e-11)
    a = vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], options=opts)
    b = vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], method="bdf", rtol=1e-9, atol=1e-11)
    np.testing.assert_array_equal(a.events.t, b.events.t)
    np.testing.assert_array_equal(a.y_end, b.y_end)
    c = vd.simulate(p, t_end=1.0, y0=y0, t_eval=[], options=opts, method="adams")  # a shortcut wins
    assert c.settings["method"] == "adams" and c.settings["rtol"] == 1e-9


def test_resolve_turns_auto_into_a_method_with_its_reason():
    o, why = SolverOptions().resolve(vd.Params())
    assert o.method == "verner" and "non-stiff" in why
    o, why = SolverOptions(fixed_step=1e-4).resolve(vd.Params())
    assert o.method == "dopri5" and "fixed step" in why
    o, why = SolverOptions(method="adams").resolve(vd.Params())
    assert o.method == "adams" and why is None
    with pytest.raises(ValueError, match=r"^method = 'auto' is out of range: .*resolve"):
        SolverOptions().to_core()


def test_old_imports_from_simulate_still_work():
    from vibrodrill.core.simulation import AUTO_STIFFNESS, BDF_NARROW_RTOL, choose_method, make_options

    assert AUTO_STIFFNESS == 3.0 and BDF_NARROW_RTOL == 1e-10
    assert choose_method(vd.Params())[0] == "verner"
    assert make_options(method="verner", rtol=1e-9).method == _core.Method.Verner


def test_one_version_read_by_the_metadata_and_by_cmake():
    assert _version.__version__ == importlib.metadata.version("vibrodrill") == _core.__version__


# A 1-DOF block on falling friction (striker decoupled): a stick-slip cycle, so every bit mode occurs.
STICK_SLIP = vd.Params(m1=1.0, k1=100.0, k2=1e-9, m2=1.0, c2=0.0, mu=0.5, v=0.2, v_cr=0.5, impact=False)


def test_result_codes_are_the_core_enum_tables_and_mean_what_they_name():
    # Fact: the names of the event kinds, bit modes and stop reasons are the core's EnumTables (a code indexes
    # its name), unchanged; the run agrees with them: after a stick the bit is stuck and after a slip it slides,
    # the samples in STICK hold the bit still and those in SLIP_FORWARD / SLIP_BACKWARD move it that way.
    assert simulation.EVENT_KINDS == _core.EVENT_KINDS == ("stick", "slip", "reversal", "contact_on", "contact_off")
    assert simulation.BIT_MODES == _core.BIT_MODES == ("stick", "slip_forward", "slip_backward")
    assert _core.STOP_REASONS == ("reached_t_end", "interrupted", "budget", "zeno", "solver_failure")
    codes = (simulation.STICK, simulation.SLIP_FORWARD, simulation.SLIP_BACKWARD)
    assert [simulation.BIT_MODES[c] for c in codes] == ["stick", "slip_forward", "slip_backward"]
    assert codes == (0, 1, 2)
    for bad in (-1, len(simulation.BIT_MODES)):  # the vector field takes exactly the table's codes
        with pytest.raises(ValueError, match=rf"bit_mode = {bad} is out of range: must be 0, 1 or 2$"):
            _core.vector_field(_core.Params(), [0.0] * 4, bad, False)
    r = vd.simulate(STICK_SLIP, t_end=5.0, t_eval=np.arange(5001) * 1e-3)
    ev = r.events
    assert set(ev.kind) == {"stick", "slip"}
    assert np.all(ev.mode[ev.kind == "stick"] == simulation.STICK)
    assert np.all(ev.mode[ev.kind == "slip"] != simulation.STICK) and np.any(ev.kind == "slip")
    u = r.bit_velocity
    assert np.all(u[r.mode == simulation.STICK] == 0.0) and np.any(r.mode == simulation.STICK)
    assert np.all(u[r.mode == simulation.SLIP_FORWARD] >= -1e-9) and np.any(u[r.mode == simulation.SLIP_FORWARD] > 0)
    assert np.all(u[r.mode == simulation.SLIP_BACKWARD] <= 1e-9)


def test_counters_are_the_core_stats_table_in_order():
    # Fact: Solution.stats is the core's FieldTable<Stats>, row by row and in order: counts are ints, times are
    # floats in seconds that add up to the run over the bit modes; the stub lists the same names.
    r = vd.simulate(STICK_SLIP, t_end=5.0, t_eval=[])
    rows = _core.Stats.fields()
    assert list(r.stats) == _names(_core.Stats) == _stub_members("Stats")
    for f in rows:
        assert f.kind in ("count", "real") and (f.unit == "s") == (f.kind == "real"), f.name
        assert isinstance(r.stats[f.name], int if f.kind == "count" else float), f.name
    in_modes = sum(r.stats[f"time_{m}"] for m in simulation.BIT_MODES)
    assert in_modes == pytest.approx(5.0, abs=1e-12) and r.stats["events"] == len(r.events)
