"""Reproduce the paper's section 4: every figure's counterpart, every reported number, and the calibration of
the two parameters the paper does not give (``v_cr`` and the gap).

``vibrodrill paper --out DIR`` (or :func:`reproduce`) writes ``figNN_*.png``, ``calibration_*.png``,
``design_map.png`` and ``REPRODUCTION.md`` into ``DIR``. The scenes and their settings are in :mod:`.scenes`
(one frozen :class:`Config`), the figures in :mod:`.figures`, the verdicts and the markdown in :mod:`.report`,
the merging of the launches' readings into numbers with their spread and one verdict in :mod:`.ensemble`.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from .._support.checks import require
from .._support.parallel import PartialInterrupt, Progress, ProgressArg, parallel_map
from ..core.params import Params
from . import figures
from .report import Launch, calibrate, ensemble_claims, markdown
from .scenes import PAPER, Config, Scene, SceneSpec, beta_scene_name, map_scene_name, run_scene, scene_specs

#: Steps after the runs: the four figure groups, the design map and the report.
_AFTER_RUNS = ("figures 6-11", "figures 12-18", "figures 19-27", "calibration figures", "design map",
               "REPRODUCTION.md")


def reproduce(out: str | Path, progress: ProgressArg = None, quick: bool = False,
              config: Config | None = None) -> dict[str, Any]:
    """Regenerate the counterparts of Figs 6-27, the calibration plots, the design map and REPRODUCTION.md.

    Parameters
    ----------
    out : str or Path
        Output folder (created).
    progress : bool, None or callable
        Progress bars on stderr (tqdm) over the runs and the figures (by default only where a person watches:
        a terminal or a notebook), always (``True``), nothing (``False``), or ``progress(done, total)``.
    quick : bool
        A smoke run, ``Config.quick()``: 12-s scenes and coarse sweeps (for tests); the numbers are then not
        the paper's steady state.
    config : Config, optional
        What to simulate (default ``Config()``, or ``Config.quick()`` with ``quick``).

    Returns
    -------
    dict
        ``{"figures": [paths], "report": path, "rows": [...], "scenes": {name: Summary},
        "launches": [{name: Summary} per launch], "calibrated": {"v_cr": ..., "gap": ...}}``; ``scenes`` and
        ``calibrated`` are the first launch's (the figures'), ``rows`` the ensemble's.

    Raises
    ------
    KeyboardInterrupt
        Ctrl-C during the runs (the report needs every one): its ``partial`` holds the scenes run, by
        ``(scene name, launch)``.
    """
    cfg = require("config", config, Config) if config is not None else (Config.quick() if quick else Config())
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    base = Params()
    specs = scene_specs(cfg, base)
    mapped = parallel_map(partial(run_scene, config=cfg), specs, progress=progress, desc="paper runs", unit="runs",
                          failed=lambda s: bool(s.failure))
    if mapped.interrupted:  # the report needs every run
        done = {(spec.name, spec.launch): s for spec, s in zip(specs, mapped.results) if s is not None}
        raise PartialInterrupt(f"reproduction interrupted: {len(done)} of {len(specs)} runs done, in .partial "
                               "((scene name, launch) -> Scene)", done)
    runs = launches(cfg, specs, mapped.results)
    first = runs[0]
    scenes = first.scenes

    written: list[Path] = []
    with Progress(len(_AFTER_RUNS), progress, desc="paper figures", unit="steps") as bar:
        figures.figures_no_impact(scenes["no_impact"], cfg, out, written)
        bar.step()
        figures.figures_impact(scenes["impact"], out, written)
        bar.step()
        figures.figures_beta({b: scenes[beta_scene_name(b, "frequency_ratio")] for b in cfg.betas}, cfg, out,
                             written)
        bar.step()
        cal = first.cal
        figures.figure_calibration("v_cr", "v_cr", np.array(cfg.vcr_grid), [s for _, s in cal.vcr_rows], base.v_cr,
                                   out, written)
        figures.figure_calibration("gap", "gap", np.array(cfg.gap_grid), [s for _, s in cal.gap_rows], base.gap,
                                   out, written)
        bar.step()
        figures.figure_design_map(cfg.map_betas, cfg.map_ratios, first.regimes, out, written)
        bar.step()
        rows = ensemble_claims(cfg, base, runs)
        report = out / "REPRODUCTION.md"
        report.write_text(markdown(cfg, base, rows, runs, written))
        bar.step()
    return {
        "figures": written,
        "report": report,
        "rows": rows,
        "scenes": {name: s.summary for name, s in scenes.items()},
        "launches": [{name: s.summary for name, s in r.scenes.items()} for r in runs],
        "calibrated": {"v_cr": cal.v_cr, "gap": cal.gap},
    }


def launches(config: Config, specs: Sequence[SceneSpec], scenes: Sequence[Scene | None]) -> list[Launch]:
    """The runs grouped by launch (``scenes[i]`` is the run of ``specs[i]``), each with the calibration and the
    regime map read from its own scenes."""
    out = []
    for k in config.launch_ids:
        mine = {spec.name: s for spec, s in zip(specs, scenes) if s is not None and spec.launch == k}
        regimes = np.array([[mine[map_scene_name(b, r)].summary.regime for r in config.map_ratios]
                            for b in config.map_betas])
        out.append(Launch(k, mine, calibrate(config, mine), regimes))
    return out


__all__ = ["PAPER", "Config", "launches", "reproduce"]
