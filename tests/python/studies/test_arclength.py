"""Pseudo-arclength continuation of periodic orbits (continue_orbit(method="arclength")): bifurcations located on
the branch, step control, and the arguments."""

import sys

import numpy as np
import pytest

import vibrodrill as vd
from vibrodrill.studies.orbits import adjugate, bifurcation_tests, continue_orbit

# A period-1 cycle with stick, slip, contact on and off in every period; it period-doubles near gap = 23.3 mm.
STICK_CYCLE = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)


@pytest.fixture(scope="module")
def pd_branch():
    return continue_orbit(STICK_CYCLE, "gap", [0.0225, 0.0245], method="arclength")


def test_adjugate_has_the_pair_products_as_eigenvalues():
    # Fact: for a 3x3 matrix, adj(J) = det(J) inv(J) has eigenvalues lambda_i lambda_j (i < j); the Neimark-Sacker
    # test det(adj J - I) is prod (lambda_i lambda_j - 1), also for a singular J (a sticking orbit).
    rng = np.random.default_rng(1)
    for J in (rng.normal(size=(3, 3)), np.diag([0.5, 2.0, 0.0])):
        lam = np.linalg.eigvals(J)
        pairs = np.array([lam[0] * lam[1], lam[0] * lam[2], lam[1] * lam[2]])
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(adjugate(J))), np.sort_complex(pairs),
                                   atol=1e-12)
        assert bifurcation_tests(J)["neimark_sacker"] == pytest.approx(float(np.prod(pairs - 1).real), abs=1e-12)


def test_arclength_locates_the_period_doubling_that_natural_continuation_brackets(pd_branch):
    # Cross-check: natural continuation (studies/test_orbits.py) brackets a period doubling between gap = 22.5 and 24.2
    # mm; arclength locates it to a point where a multiplier is -1 to within 1e-6, the stable orbit before it and
    # the unstable one after it on the branch.
    b = pd_branch
    assert b.method == "arclength" and b.stopped == "left the range"
    (pd,) = [pt for pt in b.points if pt.kind == "period_doubling"]
    assert 0.0225 < pd.value < 0.0242
    assert np.min(np.abs(pd.orbit.multipliers + 1)) < 1e-6
    assert abs(pd.test) < 1e-8 and pd.orbit.residual < 1e-9
    before = [o for v, o in zip(b.values, b.orbits) if v < pd.value]
    after = [o for v, o in zip(b.values, b.orbits) if v > pd.value]
    assert all(o.stable for o in before) and not any(o.stable for o in after)
    assert (pd.value, "period_doubling") in b.bifurcations


def test_arclength_branch_is_on_the_orbits_and_its_arclength_grows(pd_branch):
    # Invariant: every point is a fixed point of the Poincare map at its own parameter, and the arclength
    # increases strictly along the branch; it ends where the next step left the range, that point dropped (the
    # one rule of arclength and boundary continuation: only points inside the range or box are kept).
    b = pd_branch
    assert all(o is not None and o.residual < 1e-9 for o in b.orbits)
    assert all(o.params.gap == pytest.approx(v, rel=1e-12) for v, o in zip(b.values, b.orbits))
    assert np.all(np.diff(b.arclength) > 0) and b.arclength[0] == 0
    assert b.stopped == "left the range" and np.all((b.values >= 0.0225) & (b.values <= 0.0245))
    assert b.values.flags.writeable is False and b.arclength.flags.writeable is False


@pytest.mark.parametrize("kwargs, message", [
    (dict(method="pseudo"), r"method = 'pseudo' is out of range"),
    (dict(step=0.01), r"step = 0.01 is out of range: only with method='arclength'"),
    (dict(method="arclength", step=-1.0), r"step = -1.0 is out of range"),
    (dict(method="arclength", step=0.5, max_step=0.1), r"step = 0.5 is out of range: must be within"),
    (dict(method="arclength", max_points=1), r"max_points = 1 is out of range"),
])
def test_arclength_arguments_are_checked(kwargs, message):
    with pytest.raises(ValueError, match=message):
        continue_orbit(STICK_CYCLE, "gap", [0.0225, 0.0245], **kwargs)


def test_arclength_needs_a_start_and_a_different_stop():
    with pytest.raises(ValueError, match="needs a start and a different stop"):
        continue_orbit(STICK_CYCLE, "gap", [0.0225], method="arclength")


# A period-1 slip-only cycle (inelastic contact) whose branch in mu folds back at mu = 0.7496.
SLIP_CYCLE = vd.Params(gap=0.01, c0=60000.0)


def test_arclength_passes_the_fold_where_natural_continuation_jumps_off():
    # Fact: at a fold a real multiplier reaches +1 and the branch turns back, stable on one side and unstable on
    # the other. Natural continuation in mu cannot pass it: at mu = 0.75 (just past the fold) Newton lands on a
    # different orbit (its impact velocity jumps from 0.87 to 1.7 m/s). Arclength turns at the fold, locates it,
    # and returns below it on the unstable branch.
    natural = continue_orbit(SLIP_CYCLE, "mu", [0.7495, 0.75])
    jump = np.max(np.abs(natural.orbits[1].z - natural.orbits[0].z))
    assert jump > 0.3

    b = continue_orbit(SLIP_CYCLE, "mu", [0.72, 0.8], method="arclength", max_points=60, max_step=0.3)
    (fold,) = [pt for pt in b.points if pt.kind == "fold"]
    assert fold.value == pytest.approx(0.7496, abs=1e-4) and b.values.max() < fold.value + 1e-6
    assert np.min(np.abs(fold.orbit.multipliers - 1)) < 1e-6
    assert b.stopped == "left the range" and b.values.min() >= 0.72  # the point back below the start is dropped
    assert b.values[-1] < fold.value - 1e-3 and not b.orbits[-1].stable  # turned back, on the other branch
    turn = int(np.argmax(b.values))
    assert all(o.stable for o in b.orbits[:turn - 1]) and not any(o.stable for o in b.orbits[turn + 2:])
    # the two branches are different orbits at the same mu: the one returned to is not the one started from
    upper = [o for o in b.orbits[turn + 2:] if o.params.mu > 0.73]
    lower = [o for o in b.orbits[:turn - 1] if o.params.mu > 0.73]
    assert upper and lower and abs(upper[-1].z[2] - lower[0].z[2]) > 0.05


def test_continue_cli_with_arclength_prints_the_fold_and_writes_the_branch(tmp_path, capsys):
    from vibrodrill.cli import main

    png, csv = tmp_path / "fold.png", tmp_path / "fold.csv"
    args = ["continue", "mu", "0.72", "0.8", "--method", "arclength", "--max-points", "100", "--set", "gap=0.01",
            "--set", "c0=60000", "--plot", str(png), "--csv", str(csv), "--no-progress"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "fold at mu = 0.7496" in out and "stopped: left the range" in out
    assert png.read_bytes()[:4] == b"\x89PNG"
    rows = csv.read_text().splitlines()[1:]
    mus = [float(r.split(",")[0]) for r in rows]
    assert max(mus) == pytest.approx(0.7496, abs=1e-4) and min(mus) >= 0.72  # out to the fold and back
    assert mus[-1] < max(mus) - 1e-3  # turned back at the fold


def test_a_branch_that_stops_at_the_onset_of_sticking_says_so():
    # The paper's drill at beta = 0.4: following its period-1 impact orbit down in frequency ratio, the bit's
    # lowest slip velocity falls to zero near omega2/omega1 = 0.721 and a stick appears at zero depth; the orbit
    # does not continue smoothly past it, so the corrector stops there. The branch's end is reported as a grazing
    # whose stick margin (the lowest forward-slip bit velocity) is within 1e-5 m/s of zero.
    from vibrodrill.studies.orbits import grazing_margins

    # The branch of the orbit of period 0.213 s, found at 0.75 from the default launch. (At 0.775 the shooting from
    # the default launch may land on another period-1 impact orbit, of period 0.63 s, depending on the transient:
    # that branch ends at a contact grazing, the next test.)
    p = vd.Params().with_axes({"beta": 0.4, "frequency_ratio": 0.75})
    b = continue_orbit(p, "frequency_ratio", [0.75, 0.6], method="arclength")
    assert b.orbits[0].period == pytest.approx(0.2128, abs=1e-3)
    assert b.stopped.startswith("step below min_step (the branch ends where the sequence changes")
    end = b.points[-1]
    assert end.kind == "grazing" and end.margin == "stick" and "'stick': 1" in end.detail
    assert 0 < end.test < 1e-5 and end.value == pytest.approx(0.721, abs=1e-3)
    assert grazing_margins(end.orbit)["stick"] == pytest.approx(end.test, abs=1e-8)
    assert "stick" not in end.orbit.events  # the orbit itself still slips throughout


def test_a_branch_that_stops_at_a_contact_grazing_says_so():
    # The paper's drill at beta = 0.4 has a second period-1 impact orbit at omega2/omega1 = 0.775, of period 0.63 s
    # (one blow every three stick-slip cycles). Followed down in frequency ratio, the highest point of the
    # striker's free flight rises to the gap near 0.7450: a new touch appears at zero depth and, past it, the map
    # returns at that touch (period 0.24 s), so the branch ends there. Its end is reported as a grazing of the
    # contact margin (the highest free-flight x2 less the gap), within 1e-5 m of zero.
    from vibrodrill.studies.orbits import grazing_margins

    p = vd.Params().with_axes({"beta": 0.4, "frequency_ratio": 0.775})
    b = continue_orbit(p, "frequency_ratio", [0.775, 0.6], method="arclength",
                       z0=[-0.03555749, -0.46817718, 0.45851184])
    assert b.orbits[0].period == pytest.approx(0.631, abs=1e-3)
    assert "a new touch of the gap moves the return" in b.stopped
    end = b.points[-1]
    assert end.kind == "grazing" and end.margin == "contact"
    assert -1e-5 < end.test <= 0 and end.value == pytest.approx(0.7450, abs=1e-3)
    assert grazing_margins(end.orbit)["contact"] == pytest.approx(end.test, abs=1e-12)


def test_arclength_orbits_report_the_correctors_iterations(pd_branch):
    # Fact: each orbit of the branch carries the Newton iterations that put it on the branch: the first one
    # those of the shooting that found it, every later one those of the bordered corrector (at least one: the
    # tangent predictor is off the curved branch; at most its 8).
    from vibrodrill.studies.orbits import find_periodic_orbit

    first = find_periodic_orbit(STICK_CYCLE.replace(gap=0.0225))
    its = [o.iterations for o in pd_branch.orbits]
    assert its[0] == first.iterations > 0
    assert all(1 <= it <= 8 for it in its[1:])


def _interrupt_follow_past(monkeypatch, gap):
    """Ctrl-C (``_thread.interrupt_main``, the SIGINT path) once the arclength corrector reaches ``gap``; returns
    the calls of the locating helpers made after it."""
    import _thread

    lc = sys.modules["vibrodrill.studies.orbits"]
    real_follow, calls = lc.follow, []

    def follow(fn, *args, **kwargs):
        def fn_with_ctrl_c(u):
            out = fn(u)
            if out[3].q[0] > gap:
                _thread.interrupt_main()
            return out
        return real_follow(fn_with_ctrl_c, *args, **kwargs)

    def counted(name):
        real = getattr(lc, name)
        return lambda *a, **k: (calls.append(name), real(*a, **k))[1]

    monkeypatch.setattr(lc, "follow", follow)
    for name in ("locate_zero", "locate_change", "_probe_end"):
        monkeypatch.setattr(lc, name, counted(name))
    return calls


def test_ctrl_c_during_arclength_skips_the_locating_and_keeps_the_branch(monkeypatch):
    # A Ctrl-C past the period doubling (gap = 23.3 mm) ends the branch there: the orbits followed are kept and
    # marked interrupted, and none of the shooting solves that locate the crossings runs after it.
    calls = _interrupt_follow_past(monkeypatch, 0.0236)
    with pytest.warns(RuntimeWarning, match=r"continuation interrupted: \d+ points done"):
        b = continue_orbit(STICK_CYCLE, "gap", [0.0225, 0.0245], method="arclength")
    assert b.interrupted and b.stopped == "interrupted" and calls == [] and b.points == ()
    assert len(b.orbits) >= 3 and all(o is not None and o.residual < 1e-9 for o in b.orbits)
    assert b.values.max() > 0.0233  # past the crossing that would have been located


def test_second_ctrl_c_while_locating_keeps_the_branch(monkeypatch):
    # A Ctrl-C that lands while the period doubling is being located (after the branch was followed) does not
    # escape: the branch comes back whole, marked interrupted.
    import _thread

    lc = sys.modules["vibrodrill.studies.orbits"]
    real = lc.locate_zero

    def locate_zero_with_ctrl_c(*args, **kwargs):
        _thread.interrupt_main()
        return real(*args, **kwargs)

    monkeypatch.setattr(lc, "locate_zero", locate_zero_with_ctrl_c)
    with pytest.warns(RuntimeWarning, match=r"continuation interrupted: \d+ points done"):
        b = continue_orbit(STICK_CYCLE, "gap", [0.0225, 0.0245], method="arclength")
    assert b.interrupted and b.stopped == "interrupted"
    assert b.values[-1] > 0.024 and all(o is not None and o.residual < 1e-9 for o in b.orbits)
