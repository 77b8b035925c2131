"""Is a committed REPRODUCTION.md what the code produces now? Two reports compared number by number.

Text is compared as text (a verdict, a regime's name, a claim must be the same words), numbers with a tolerance
that suits how they were printed: a number that every launch printed alike must agree to half a unit of its last
printed digit (it is well conditioned: the launches did not move it), and a number given as ``mean [min, max]``
over the launches (a chaotic reading) must have a range that overlaps the other report's, widened by that half
unit. ``vibrodrill paper --check DIR`` regenerates the report and compares it with ``DIR/REPRODUCTION.md``; the
suite does the same for a cheap subset of the claims (tests/python/paper/test_staleness.py).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

#: A number as the report prints it, with the ensemble's range when the launches differ.
_VALUE = re.compile(r"(\d+(?:\.\d+)?(?:e[-+]?\d+)?)(?: \[(\d+(?:\.\d+)?(?:e[-+]?\d+)?), "
                    r"(\d+(?:\.\d+)?(?:e[-+]?\d+)?)\])?")


@dataclass(frozen=True)
class Value:
    """One printed number: the interval it stands for, widened by half a unit of its last printed digit."""

    lo: float
    hi: float

    @classmethod
    def parse(cls, m: re.Match[str]) -> Value:
        text, lo, hi = m.group(1), m.group(2), m.group(3)
        half = _half_unit(text)
        a, b = (float(lo), float(hi)) if lo is not None else (float(text), float(text))
        return cls(a - half * max(1.0, abs(a)) if "e" in text else a - half,
                   b + half * max(1.0, abs(b)) if "e" in text else b + half)

    def overlaps(self, other: Value) -> bool:
        return self.lo <= other.hi and other.lo <= self.hi


def _half_unit(text: str) -> float:
    """Half a unit of the last printed digit (relative, for a number printed with an exponent)."""
    if "e" in text:
        mantissa = text.split("e")[0]
        return 0.5 * 10.0 ** -(len(mantissa.split(".")[1]) if "." in mantissa else 0)
    return 0.5 * 10.0 ** -(len(text.split(".")[1]) if "." in text else 0)


def _split(line: str) -> tuple[list[str], list[Value]]:
    words, values, at = [], [], 0
    for m in _VALUE.finditer(line):
        words.append(line[at:m.start()])
        values.append(Value.parse(m))
        at = m.end()
    words.append(line[at:])
    return words, values


def line_differences(committed: str, fresh: str) -> str:
    """Why two lines of a report disagree ("" when they agree): other words, or a number out of tolerance."""
    cw, cv = _split(committed)
    fw, fv = _split(fresh)
    if cw != fw:
        return f"the text differs:\n  committed: {committed}\n  now:       {fresh}"
    bad = [(i, a, b) for i, (a, b) in enumerate(zip(cv, fv)) if not a.overlaps(b)]
    if bad:
        where = ", ".join(f"number {i + 1}: [{a.lo:.6g}, {a.hi:.6g}] vs [{b.lo:.6g}, {b.hi:.6g}]" for i, a, b in bad)
        return f"{where}:\n  committed: {committed}\n  now:       {fresh}"
    return ""


def report_differences(committed: str, fresh: str, only: Sequence[str] | None = None) -> list[str]:
    """Every line of ``fresh`` (a REPRODUCTION.md) that the committed one does not match; with ``only``, just the
    claims table's rows whose claim is in it (the committed report must have each of them)."""
    if only is None:
        c_lines, f_lines = committed.splitlines(), fresh.splitlines()
        if len(c_lines) != len(f_lines):
            return [f"{len(c_lines)} lines committed, {len(f_lines)} now"]
        return [d for a, b in zip(c_lines, f_lines) if (d := line_differences(a, b))]
    rows = {_claim(line): line for line in committed.splitlines() if _claim(line)}
    out = []
    for line in fresh.splitlines():
        claim = _claim(line)
        if claim in only:
            if claim not in rows:
                out.append(f"claim {claim!r} is not in the committed report")
            elif d := line_differences(rows[claim], line):
                out.append(d)
    return out


def _claim(line: str) -> str:
    """The claim of a row of the claims table ("" for any other line)."""
    cells = line.split(" | ")
    return cells[0][2:] if line.startswith("| ") and len(cells) == 5 else ""
