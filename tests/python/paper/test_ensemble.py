"""The reproduction over an ensemble of launches: numbers with their spread, verdicts that hold for every launch
or say "sensitive", and the same verdicts when other launches are drawn."""

from __future__ import annotations

import dataclasses
from functools import partial

import numpy as np
import pytest

from vibrodrill._support.parallel import parallel_map
from vibrodrill.core.params import Params
from vibrodrill.paper import Config, launches
from vibrodrill.paper.check import line_differences, report_differences
from vibrodrill.paper.ensemble import SENSITIVE, merge_table_line, merge_texts, merge_verdict
from vibrodrill.paper.report import ensemble_claims, table_row
from vibrodrill.paper.scenes import launch_state, run_scene, scene_specs


def test_numbers_the_launches_print_alike_stay_and_the_others_get_their_spread():
    # Definition: a number every launch prints the same is that number; one that differs is "mean [min, max]"
    # at the precision it was printed with; the text around the numbers is kept.
    merged = merge_texts(["29.52 rad/s, stick 2.5 %, 3 cycles", "29.54 rad/s, stick 2.5 %, 3 cycles",
                          "29.56 rad/s, stick 2.5 %, 3 cycles"], [0, 1, 2])
    assert merged == "29.54 [29.52, 29.56] rad/s, stick 2.5 %, 3 cycles"
    assert merge_texts(["swing 2.77e3 m/s", "swing 2.87e3 m/s"], [0, 1]) == "swing 2.82e+03 [2.77e+03, 2.87e+03] m/s"


def test_launches_that_differ_in_words_are_listed_with_the_launches_that_gave_them():
    merged = merge_texts(["irregular (period-0)", "stick_slip (period-1)", "irregular (period-0)"], [0, 1, 2])
    assert merged == "irregular (period-0) (launches 0, 2); stick_slip (period-1) (launch 1)"
    # a table row is merged cell by cell, so the table keeps its columns
    row = merge_table_line(["| 0.03 | 29.525 | irregular |", "| 0.03 | 29.527 | stick_slip |"], [0, 1])
    assert row == "| 0.03 | 29.526 [29.525, 29.527] | irregular (launch 0); stick_slip (launch 1) |"


def test_a_verdict_is_given_only_when_every_launch_gives_it():
    assert merge_verdict(["reproduced"] * 3, [0, 1, 2], 1e-12) == ("reproduced", "")
    verdict, why = merge_verdict(["reproduced", "not reproduced", "reproduced"], [0, 1, 2], 1e-12)
    assert verdict == SENSITIVE
    assert "'reproduced' for launches 0, 2" in why and "'not reproduced' for launch 1" in why and "1e-12" in why


def test_launch_states_are_rest_and_rest_moved_by_the_perturbation_one_component_at_a_time():
    assert np.array_equal(launch_state(0, 1e-12), np.zeros(4))
    moved = np.array([launch_state(k, 1e-12) for k in range(1, 9)])
    assert np.array_equal(moved, 1e-12 * np.vstack([np.eye(4), -np.eye(4)]))
    with pytest.raises(ValueError, match="launches"):
        Config(launches=0)
    with pytest.raises(ValueError, match="perturbation"):
        Config(perturbation=0.0)


def test_a_committed_number_must_agree_to_its_printed_digit_and_a_range_must_overlap():
    # Conditioning: a number the launches printed alike agrees to half its last digit; a chaotic reading's range
    # overlaps; words must be the same.
    assert line_differences("| f | 29.33 rad/s |", "| f | 29.334 rad/s |") == ""
    assert line_differences("| f | 29.33 rad/s |", "| f | 29.34 rad/s |") != ""
    assert line_differences("| f | 29.52 [29.51, 29.53] |", "| f | 29.54 [29.53, 29.56] |") == ""
    assert line_differences("| f | 29.52 [29.51, 29.53] |", "| f | 29.58 [29.56, 29.60] |") != ""
    assert "text differs" in line_differences("| r | irregular |", "| r | stick_slip |")
    committed = "| claim a | p | 1.00 | reproduced | w |\n| claim b | p | 2.00 | reproduced | w |\n"
    fresh = "| claim b | p | 2.00 | not reproduced | w |\n"
    assert report_differences(committed, fresh, only=["claim a"]) == []
    assert len(report_differences(committed, fresh, only=["claim b"])) == 1


def _ensemble_rows(config: Config) -> list[tuple[str, str, str, str, str]]:
    """The claims table of a reproduction without its figures."""
    base = Params()
    specs = scene_specs(config, base)
    mapped = parallel_map(partial(run_scene, config=config), specs, progress=False)
    return ensemble_claims(config, base, launches(config, specs, mapped.results))


def test_the_verdicts_are_the_same_when_other_launches_are_drawn():
    # The reproduction's promise (issue 19): its verdicts do not depend on the launch. The quick reproduction
    # from launches 0-1 and from launches 1-2 (each 1e-12 from rest) gives every claim the same verdict, unless
    # one of the two ensembles already calls it sensitive to the launch.
    quick = Config.quick()
    first = _ensemble_rows(quick)
    other = _ensemble_rows(dataclasses.replace(quick, first_launch=1))
    assert [r[0] for r in first] == [r[0] for r in other]
    for a, b in zip(first, other):
        assert a[3] == b[3] or SENSITIVE in (a[3], b[3]), (table_row(a), table_row(b))
