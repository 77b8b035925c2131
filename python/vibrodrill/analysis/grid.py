"""Numbers on a grid of a parameter plane: the cells of its axes, the paper's design box, how the box lies against
a region of cells (its share, its distance to them) and distances to a boundary curve's polyline.

The paper's box is defined here once (``PAPER_BOX``, ``PAPER_RATIO_RULE``, ``PAPER_BETA_STABLE``); the atlas, the
reproduction (``vibrodrill.paper``) and the command line all read it from here.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "PAPER_BETA_STABLE",
    "PAPER_BOX",
    "PAPER_RATIO_RULE",
    "box_numbers",
    "cell_edges",
    "distance_to_box",
    "polyline_distance",
]

#: The paper's frequency-ratio rule ``omega2/omega1`` in 0.75-0.8 (section 3.2.4, eq 7, repeated in section 4.2.2
#: and the conclusions).
PAPER_RATIO_RULE: tuple[float, float] = (0.75, 0.8)
#: The mass ratio ``beta`` of "a stable vibro-impact process" in section 4.2.3 (the regime map's dashed band).
PAPER_BETA_STABLE: tuple[float, float] = (0.25, 0.5)
#: The paper's claimed design box: the ratio rule and ``beta`` in 0.25-0.4, the conclusions' (section 5)
#: "stable operating mode". Section 4.2.3 states the wider ``PAPER_BETA_STABLE`` for "a stable vibro-impact
#: process"; the box is the narrower, final claim.
PAPER_BOX: dict[str, tuple[float, float]] = {"beta": (0.25, 0.4), "frequency_ratio": PAPER_RATIO_RULE}


def cell_edges(values: np.ndarray) -> np.ndarray:
    """Edges of the cells of a sorted grid axis, one cell per value: half-way between neighbours, the outer ones
    mirrored (a single value gets a cell of half its size either side, or 0.5 about 0). The regime maps draw
    these cells and the box's numbers measure them, so the numbers measure what the figure shows."""
    values = np.asarray(values, dtype=float)
    if values.size == 1:
        h = 0.5 * abs(values[0]) if values[0] != 0 else 0.5
        return np.array([values[0] - h, values[0] + h])
    mid = 0.5 * (values[1:] + values[:-1])
    return np.concatenate(([2 * values[0] - mid[0]], mid, [2 * values[-1] - mid[-1]]))


def distance_to_box(px: np.ndarray, py: np.ndarray, bx: tuple[float, float], by: tuple[float, float]) -> np.ndarray:
    dx = np.maximum(np.maximum(bx[0] - px, px - bx[1]), 0.0)
    dy = np.maximum(np.maximum(by[0] - py, py - by[1]), 0.0)
    return np.hypot(dx, dy)


def box_numbers(
    x: np.ndarray, y: np.ndarray, stable: np.ndarray, box: tuple[tuple[float, float], tuple[float, float]],
    reached: np.ndarray | None = None,
) -> dict[str, float]:
    """The paper's box against the stable region of a grid, in numbers.

    Parameters
    ----------
    x, y : ndarray
        The sorted grid values of the horizontal and vertical axes [SI].
    stable : ndarray of bool, shape (x.size, y.size)
        The stable cells.
    box : ((float, float), (float, float))
        The box's ranges on ``x`` and on ``y``.
    reached : ndarray of bool, optional
        The cells that were computed (Ctrl-C can stop a sweep before some); the others count for nothing.

    Returns
    -------
    dict of str to float or int (the counts)
        ``box_share_stable``: the share of the box's area (the part the grid covers) lying in stable cells [-]
        (NaN if the grid does not reach the box); ``box_covered``: the share of the box's area the grid covers;
        ``box_cells`` and ``box_cells_stable``: cells whose centre lies in the box, and how many are stable;
        ``box_distance_to_stable``: the shortest distance from the box to a stable cell's centre (0 when one lies
        in the box; NaN when no cell is stable) and ``box_distance_to_unstable``: the same to a cell that is not
        stable (0 when the box holds one): a box inside the stable region has the first 0 and its margin in the
        second, a box outside it the reverse. Distances are Euclidean in the axes' units (both ratios are
        dimensionless); ``stable_cells`` and ``cells``: the stable region's size and the grid's.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    st = np.asarray(stable, dtype=bool)
    done = np.ones_like(st) if reached is None else np.asarray(reached, dtype=bool)
    (bx0, bx1), (by0, by1) = box
    ex, ey = cell_edges(x), cell_edges(y)
    ox = np.clip(np.minimum(ex[1:], bx1) - np.maximum(ex[:-1], bx0), 0.0, None)
    oy = np.clip(np.minimum(ey[1:], by1) - np.maximum(ey[:-1], by0), 0.0, None)
    overlap = np.outer(ox, oy) * done
    covered = float(np.sum(overlap))
    box_area = (bx1 - bx0) * (by1 - by0)
    X, Y = np.meshgrid(x, y, indexing="ij")
    inside = (bx0 <= X) & (bx1 >= X) & (by0 <= Y) & (by1 >= Y) & done
    dist = distance_to_box(X, Y, (bx0, bx1), (by0, by1))
    to_stable = dist[st & done]
    to_unstable = dist[~st & done]
    return {
        "box_share_stable": float(np.sum(overlap * st)) / covered if covered > 0 else math.nan,
        "box_covered": covered / box_area if box_area > 0 else math.nan,
        "box_cells": int(np.sum(inside)),
        "box_cells_stable": int(np.sum(inside & st)),
        "box_distance_to_stable": float(to_stable.min()) if to_stable.size else math.nan,
        "box_distance_to_unstable": float(to_unstable.min()) if to_unstable.size else math.nan,
        "stable_cells": int(np.sum(st & done)),
        "cells": int(np.sum(done)),
    }


def polyline_distance(pts: np.ndarray, x: np.ndarray) -> float:
    """Distance from the point ``x`` to the polyline through the rows of ``pts``."""
    if len(pts) == 0:
        return math.inf
    if len(pts) == 1:
        return float(np.linalg.norm(pts[0] - x))
    a, b = pts[:-1], pts[1:]
    d = b - a
    s = np.clip(np.einsum("ij,ij->i", x - a, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-300), 0, 1)
    return float(np.min(np.linalg.norm(a + s[:, None] * d - x, axis=1)))
