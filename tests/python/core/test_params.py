"""Parameters: the paper's defaults, derived ratios, and clear errors for bad input."""

import math

import pytest

import vibrodrill as vd


def test_defaults_are_the_papers_section_4_2_1_case():
    p = vd.Params()
    assert (p.m1, p.m2, p.k1, p.k2, p.c2, p.v, p.mu) == (250.0, 100.0, 156250.0, 35156.0, 250.0, 1.5, 0.4)
    assert (p.k0, p.c0) == (9e6, 0.1)  # section 4.2.2
    assert p.omega1 == 25.0
    assert p.omega2 == pytest.approx(18.75, abs=1e-4)
    assert p.beta == pytest.approx(0.4)
    assert p.frequency_ratio == pytest.approx(0.75, abs=1e-4)
    assert p.static_friction == pytest.approx(0.4 * 250 * 9.81)
    assert p.impact and p.added_friction == "normal_force"


def test_replace_is_frozen_and_validated():
    p = vd.Params()
    with pytest.raises(Exception):  # noqa: B017 (the frozen dataclass error type is not the point)
        p.m1 = 3.0  # frozen dataclass
    q = p.replace(m2=75.0, impact=False, added_friction="literal")
    assert (q.m2, q.impact, q.added_friction) == (75.0, False, "literal")
    assert p.m2 == 100.0


def test_with_ratios_sets_m2_and_k2():
    p = vd.Params().with_ratios(beta=0.3, frequency_ratio=0.8)
    assert p.m2 == pytest.approx(75.0)
    assert p.frequency_ratio == pytest.approx(0.8)
    assert p.k2 == pytest.approx((0.8 * 25.0) ** 2 * 75.0)
    with pytest.raises(ValueError, match="beta"):
        vd.Params().with_ratios(beta=-1)


@pytest.mark.parametrize(
    "name,value,fragment",
    [
        ("m1", 0.0, "> 0"),
        ("m2", -5.0, "> 0"),
        ("k1", math.inf, "finite"),
        ("k2", math.nan, "finite"),
        ("v", 0.0, "> 0"),
        ("v_cr", -1.0, "> 0"),
        ("mu", 0.0, "> 0"),
        ("g", -9.81, "> 0"),
        ("c2", -1.0, ">= 0"),
        ("c0", -0.1, ">= 0"),
        ("k0", 0.0, "> 0"),
        ("gap", -0.01, ">= 0"),
        ("added_friction", "sideways", "normal_force"),
    ],
)
def test_bad_parameter_names_field_value_and_range(name, value, fragment):
    with pytest.raises(ValueError) as e:
        vd.Params().replace(**{name: value})
    msg = str(e.value)
    assert name in msg and fragment in msg


@pytest.mark.parametrize("name, value, what", [("m1", "heavy", "a real number"), ("impact", 1, "True or False"),
                                               ("added_friction", 1, "one of ")])
def test_a_parameter_of_the_wrong_type_is_a_type_error_naming_it(name, value, what):
    """The one rule: a value of the wrong type is a TypeError naming the field, the value, its type and the type."""
    with pytest.raises(TypeError, match=rf"^{name} = {value!r} has type {type(value).__name__}: must be {what}"):
        vd.Params().replace(**{name: value})


@pytest.mark.parametrize("kwargs, message", [
    (dict(beta="0.3"), r"^beta = '0.3' has type str: must be a real number$"),
    (dict(beta=True), r"^beta = True has type bool: must be a real number$"),
    (dict(beta=math.nan), r"^beta = nan is out of range: must be finite and > 0$"),
    (dict(frequency_ratio=10**400), r"^frequency_ratio = 1.000e\+400 is out of range: must be finite and > 0 "),
])
def test_with_ratios_converts_its_ratios_strictly(kwargs, message):
    # A string beta reached math.isfinite and came out as a TypeError naming nothing; now the one rule names it.
    with pytest.raises((TypeError, ValueError), match=message):
        vd.Params().with_ratios(**kwargs)
