"""Readings over an ensemble of launches: the same text made from each launch, merged into one that gives every
number with its spread, and one verdict that holds for every launch or says "sensitive".

The report is written once per launch (:mod:`.report`), then merged here: where the launches' texts differ only
in their numbers, each number becomes ``mean [min, max]`` (printed at the precision it was written with, the
plain number when every launch prints it the same); where they differ in words (a regime's name, a failure), the
distinct texts are listed with the launches that gave each.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

#: A number as the report prints it (no sign: a minus is text, so "29.48-29.74" is two numbers).
_NUMBER = re.compile(r"(\d+(?:\.\d+)?(?:e[-+]?\d+)?)")

#: The verdict of a claim whose launches disagree.
SENSITIVE = "sensitive"


def _merge_number(values: Sequence[str]) -> str:
    """``mean [min, max]`` of one number as each launch printed it, at its printed precision."""
    if len(set(values)) == 1:
        return values[0]
    x = [float(v) for v in values]
    spec = ".3g" if "e" in values[0] else f".{len(values[0].split('.')[1]) if '.' in values[0] else 0}f"
    mean, lo, hi = (format(v, spec) for v in (sum(x) / len(x), min(x), max(x)))
    return f"{mean} [{lo}, {hi}]"


def merge_texts(texts: Sequence[str], launches: Sequence[int]) -> str:
    """One text for the ensemble from the text of each launch (``launches``: their numbers, for the listing)."""
    parts = [_NUMBER.split(t) for t in texts]
    words = {tuple(p[0::2]) for p in parts}
    if len(words) == 1:
        merged = list(parts[0])
        for i in range(1, len(merged), 2):
            merged[i] = _merge_number([p[i] for p in parts])
        return "".join(merged)
    seen: dict[str, list[int]] = {}
    for t, k in zip(texts, launches):
        seen.setdefault(t, []).append(k)
    return "; ".join(f"{t} ({_launches(ks)})" for t, ks in seen.items())


def merge_table_line(lines: Sequence[str], launches: Sequence[int]) -> str:
    """One markdown table row (or any line) for the ensemble, merged cell by cell."""
    if len(set(lines)) == 1:
        return lines[0]
    cells = [line.split("|") for line in lines]
    if "|" not in lines[0] or len({len(c) for c in cells}) != 1:
        return merge_texts(lines, launches)
    merged = [merge_texts([c[i].strip() for c in cells], launches) for i in range(len(cells[0]))]
    return "|".join(f" {m} " if m else "" for m in merged)


def merge_verdict(verdicts: Sequence[str], launches: Sequence[int], perturbation: float) -> tuple[str, str]:
    """The ensemble's verdict and, when the launches disagree, why: ``("sensitive", "...")``; else
    ``(verdict, "")``."""
    if len(set(verdicts)) == 1:
        return verdicts[0], ""
    seen: dict[str, list[int]] = {}
    for v, k in zip(verdicts, launches):
        seen.setdefault(v, []).append(k)
    told = ", ".join(f"{v!r} for {_launches(ks)}" for v, ks in seen.items())
    return SENSITIVE, (f"sensitive to the launch: {told} (launches {perturbation:g} apart from rest): the "
                       "reading sits at the claim's threshold or the motion is chaotic there, so no one launch "
                       "decides it")


def _launches(ks: Sequence[int]) -> str:
    return ("launch " if len(ks) == 1 else "launches ") + ", ".join(str(k) for k in ks)
