"""``vibrodrill paper``: reproduce the paper's section 4 (Figs 6-27, calibration, REPRODUCTION.md), or check that a
committed reproduction is what the code produces now (``--check DIR``)."""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path
from typing import Any

from ._common import EXIT_FAILURE, EXIT_INTERRUPTED, EXIT_OK, add_progress_option, output_dir, say


def run(args: argparse.Namespace) -> int:
    """Run the reproduction and print how many claims each verdict got; with ``--check``, compare it with the
    committed one instead (1 when they differ); 130 if Ctrl-C cut it short."""
    from .. import paper

    if args.check is not None:
        committed = Path(args.check) / "REPRODUCTION.md"
        if not committed.is_file():
            raise ValueError(f"--check = {args.check!r} is out of range: it has no REPRODUCTION.md")
        scratch = tempfile.TemporaryDirectory(prefix="vibrodrill-paper-")
        out = Path(scratch.name)
    else:
        out = output_dir(args.out, "--out")
    t0 = time.perf_counter()
    try:
        res = paper.reproduce(out, progress=False if args.quiet else args.progress, quick=args.quick)
    except KeyboardInterrupt:
        say(f"interrupted: the report needs every run; the figures written so far are in {out}")
        return EXIT_INTERRUPTED
    verdicts = [row[3] for row in res["rows"]]
    counts = (f"{verdicts.count('reproduced')} reproduced, {verdicts.count('not reproduced')} not reproduced, "
              f"{verdicts.count('ambiguous')} ambiguous, {verdicts.count('sensitive')} sensitive to the launch")
    if args.check is not None:
        from ..paper.check import report_differences

        differ = report_differences(committed.read_text(), Path(res["report"]).read_text())
        scratch.cleanup()
        if differ:
            print(f"{committed} is stale: {len(differ)} lines differ from what the code produces now "
                  f"(regenerate: vibrodrill paper --out {args.check})")
            print("\n".join(differ))
            return EXIT_FAILURE
        print(f"{committed} is what the code produces now ({counts}; {time.perf_counter() - t0:.0f} s)")
        return EXIT_OK
    print(f"{len(res['figures'])} figures and {res['report']} written in {time.perf_counter() - t0:.0f} s: {counts}")
    return EXIT_OK


def register(subparsers: Any) -> None:
    """Add ``paper`` to ``vibrodrill``'s sub-commands."""
    paper = subparsers.add_parser(
        "paper",
        help="reproduce the paper's section 4: Figs 6-27, calibration, REPRODUCTION.md",
        description="Regenerate the counterpart of every figure of the paper's section 4 (Figs 6-27), the "
        "calibration sweeps of v_cr and the gap, a regime map over beta and omega2/omega1, and REPRODUCTION.md: "
        "one row per number or claim of the paper with the value reproduced, a verdict and the evidence.",
    )
    paper.add_argument("--out", default="paper", help="output folder (default ./paper)")
    paper.add_argument("--check", metavar="DIR", default=None,
                       help="regenerate into a scratch folder and compare with DIR/REPRODUCTION.md, number by "
                       "number (exit 1 if it is stale); nothing is written to DIR")
    paper.add_argument("--quick", action="store_true", help="12-s scenes and coarse sweeps (a smoke test)")
    paper.add_argument("--quiet", action="store_true", help="no progress bar (as --no-progress)")
    add_progress_option(paper)
    paper.set_defaults(func=run)
