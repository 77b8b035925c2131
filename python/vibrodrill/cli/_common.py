"""What the commands share: exit statuses, strict numeric options, output paths checked before any computation,
one-line messages on stderr, and the options and output of the sweep-type commands (``sweep``, ``regime-map``,
``continue``)."""

from __future__ import annotations

import argparse
import contextlib
import math
import sys
import tempfile
import warnings
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..core.params import AXES, DEFAULT_HOLD, HOLDS
from ..studies.sweep import DIRECTIONS_DIFFER, SweepResult

#: Exit statuses: success, a run that failed (a solver error, a budget), a user error (bad input, an output path
#: that cannot be written), Ctrl-C (128 + SIGINT, what a shell reports for a process killed by it).
EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


def say(message: str) -> None:
    """One line on stderr, prefixed ``vibrodrill: ``."""
    print(f"vibrodrill: {message}", file=sys.stderr, flush=True)


def finite_number(text: str) -> float:
    """An argparse ``type``: a finite float (``float`` alone takes ``nan``, ``inf`` and turns ``1e400`` into inf)."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return x


# ------------------------------------------------------------------------------------------------ output paths


def _reason(e: OSError) -> str:
    return e.strerror or type(e).__name__


def _creatable_folder(folder: Path, option: str, path: str | Path) -> None:
    """Check that ``folder`` is, or can be made, a writable folder, creating nothing: its nearest existing
    ancestor is a folder that can be written (a missing folder is made when the output is written, by
    :func:`created`, the same way for every output option)."""
    probe = folder
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir():
        raise ValueError(f"{option} = {str(path)!r} is out of range: {str(probe)!r} is a file, not a folder")
    try:
        with tempfile.TemporaryFile(dir=probe):  # the one sure test of writability (os.access lies for root)
            pass
    except OSError as e:
        raise ValueError(f"{option} = {str(path)!r} is out of range: cannot write in {str(probe)!r} "
                         f"({_reason(e)})") from None


def output_dir(path: str | Path, option: str) -> Path:
    """The folder ``path`` of ``option``, checked before any computation: a writable folder, or one that can be
    made (it is made only when something is written, by :func:`created`).

    Raises
    ------
    ValueError
        Naming the option and the path: it names a file, it cannot be made (an ancestor is a file, say) or it
        cannot be written.
    """
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ValueError(f"{option} = {str(path)!r} is out of range: it names a file, not a folder")
    _creatable_folder(p, option, path)
    return p


def output_file(path: str | Path, option: str) -> Path:
    """The file ``path`` of ``option``, checked writable before any computation (its folder may be missing: it is
    made when the file is written, as for every output option; nothing is created by the check).

    Raises
    ------
    ValueError
        Naming the option and the path: it names a folder, its folder cannot be made, or it cannot be written.
    """
    p = Path(path)
    if p.is_dir():
        raise ValueError(f"{option} = {str(path)!r} is out of range: it names a folder, not a file")
    _creatable_folder(p.parent, option, path)
    if p.exists():
        try:
            with open(p, "a"):
                pass
        except OSError as e:
            raise ValueError(f"{option} = {str(path)!r} is out of range: cannot write this file "
                             f"({_reason(e)})") from None
    return p


def created(path: str | Path, folder: bool = False) -> Path:
    """``path`` with its folder (``path`` itself if ``folder``) made if missing: called just before writing."""
    p = Path(path)
    (p if folder else p.parent).mkdir(parents=True, exist_ok=True)
    return p


def figure_file(path: str | Path, option: str) -> Path:
    """The figure file ``path`` of ``option``: a format matplotlib writes, and a writable file (see
    :func:`output_file`); the path ``savefig`` will write."""
    from ..plotting import figure_path

    return output_file(figure_path(path, option), option)


# ----------------------------------------------------------------------------------------- sweep-type commands


def add_axis_range(parser: argparse.ArgumentParser, what: str, n_default: int) -> None:
    """``PARAM START STOP --n N``: the one axis and its range, shared by ``sweep`` and ``continue``."""
    parser.add_argument("param", choices=AXES, metavar="PARAM", help=f"{what}, one of {', '.join(AXES)}")
    parser.add_argument("start", type=finite_number, metavar="START", help="first value (SI units)")
    parser.add_argument("stop", type=finite_number, metavar="STOP", help="last value (SI units)")
    parser.add_argument("--n", type=int, default=n_default, help=f"number of values (default {n_default})")


def add_run_options(p: argparse.ArgumentParser) -> None:
    """``--t-end``, ``--t-settle``, ``--workers``, ``--set``, ``--csv``, ``--plot``, ``--no-progress``."""
    p.add_argument(
        "--t-end", type=finite_number, default=60.0, metavar="T", help="simulated time per point [s] (default 60)"
    )
    p.add_argument(
        "--t-settle",
        type=finite_number,
        default=None,
        metavar="T",
        help="start of the measured tail [s] (default t_end / 2)",
    )
    p.add_argument("--workers", type=int, default=None, metavar="W", help="threads (default: all cores)")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a base parameter, e.g. --set gap=0.02 --set impact=false",
    )
    p.add_argument("--csv", default=None, metavar="FILE", help="write the table as CSV")
    p.add_argument("--plot", default=None, metavar="FILE", help="write the figure (PNG, PDF, ...)")
    add_progress_option(p)


def add_progress_option(p: argparse.ArgumentParser) -> None:
    """``--progress`` / ``--no-progress`` into ``args.progress``: True, False, or None (the default: a bar on
    stderr only when it is a terminal, so that pipes and logs get no carriage-return frames)."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--progress", dest="progress", action="store_const", const=True, default=None,
                   help="a progress bar on stderr even when it is not a terminal (default: only on a terminal)")
    g.add_argument("--no-progress", dest="progress", action="store_const", const=False,
                   help="no progress bar")


def add_hold_option(p: argparse.ArgumentParser) -> None:
    """``--hold``: what a ``beta`` axis keeps besides ``m1`` (``Params.with_ratios``)."""
    p.add_argument(
        "--hold",
        choices=HOLDS,
        default=DEFAULT_HOLD,
        help=f"what beta (a swept PARAM or --set beta=) keeps besides m1: the spring k2 or omega2/omega1 "
        f"(default {DEFAULT_HOLD})",
    )


#: The ``Params`` field each derived axis writes at every point (``Params.with_axes``); a plain axis writes itself.
_AXIS_SETS = {"beta": "m2", "frequency_ratio": "k2"}


def refuse_overridden_sets(items: Sequence[str], axes: Sequence[str]) -> None:
    """Refuse a ``--set NAME=VALUE`` whose field the swept axes write at every point (``--set m2=50`` with a
    ``beta`` axis, ``k2`` with ``frequency_ratio``, or the axis itself), which would otherwise be dropped unseen.

    A field the axes only read stays allowed: ``m1`` with ``beta``, or ``k2`` with ``beta`` under
    ``--hold frequency_ratio`` (it sets the ratio that is held).

    Raises
    ------
    ValueError
        Naming the ``--set`` item, the axis and the field it writes.
    """
    written = {**{_AXIS_SETS.get(a, a): a for a in axes}, **{a: a for a in axes}}
    for item in items:
        name = item.split("=", 1)[0].strip()
        if name in written:
            axis = written[name]
            how = "is the swept axis" if axis == name else f"is set by the swept axis {axis!r} at every point"
            raise ValueError(f"--set {item!r} is out of range: {name} {how}, so the value would be ignored")


def check_outputs(args: argparse.Namespace) -> None:
    """``--csv`` and ``--plot`` checked writable (and the figure format known) before anything is computed; the
    figure's path is the one ``savefig`` will write."""
    if args.csv:
        args.csv = str(output_file(args.csv, "--csv"))
    if args.plot:
        args.plot = str(figure_file(args.plot, "--plot"))


@contextlib.contextmanager
def interrupt_reported_by_the_command() -> Iterator[None]:
    """Silence the ``RuntimeWarning`` a sweep or a continuation gives when Ctrl-C cuts it short: the command
    says so itself, in one line that also names what it wrote."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"(sweep|continuation) interrupted", category=RuntimeWarning)
        yield


def print_sweep_report(result: SweepResult, what: str) -> None:
    """Points, failures, wall time and the count of each regime."""
    ok = int(np.sum(result.ok))
    regimes = Counter(str(r) for r, good in zip(result.column("regime"), result.ok) if good)
    print(
        f"{what}: {len(result)} points, {ok} ok, {len(result) - ok} failed, "
        f"{result.wall_time:.1f} s wall ({len(result) / max(result.wall_time, 1e-9):.1f} points/s)"
    )
    if regimes:
        print("regimes: " + ", ".join(f"{k} {v}" for k, v in sorted(regimes.items())))
    errors = Counter(str(e).split(":", 1)[0] for e in result.column("error") if e)
    if errors:
        print("failures: " + ", ".join(f"{k} {v}" for k, v in sorted(errors.items())))
    if DIRECTIONS_DIFFER in result.table:
        differ = result.column(DIRECTIONS_DIFFER)
        where = ", ".join(f"{result.column(result.axes[-1])[i]:g}" for i in np.flatnonzero(differ)[:10])
        more = " ..." if int(np.sum(differ)) > 10 else ""
        print(f"up and down walks differ at {int(np.sum(differ))} points" + (f": {result.axes[-1]} = {where}{more}"
                                                                             if where else ""))
    if result.interrupted:
        print("interrupted: the unfinished points are marked ok = false, error = interrupted")


def written_outputs(args: argparse.Namespace) -> str:
    """``"a.csv and b.png"``: what ``--csv`` and ``--plot`` asked for, for a message."""
    names = [name for name in (args.csv, args.plot) if name]
    return " and ".join(names) if names else "nothing (no --csv or --plot)"


#: The columns ``print_table`` shows, after the axes.
TABLE_COLUMNS = ("regime", "frequency", "stick_fraction", "impacts_per_cycle", "striker_velocity_swing")
#: Rows ``print_table`` shows in full; a longer table shows its first and last rows.
TABLE_ROWS = 40


def print_table(result: SweepResult) -> None:
    """The sweep's table on stdout (the axes and the main measures; the first and last rows of a long one), and
    how to keep it: for a command given neither ``--csv`` nor ``--plot``, which would otherwise show nothing."""
    names = [*result.axes, *(c for c in TABLE_COLUMNS if c in result.table), "error"]

    def cell(name: str, i: int) -> str:
        v = result.table[name][i]
        return f"{v:.6g}" if isinstance(v, (float, np.floating)) else str(v)

    n = len(result)
    shown = list(range(n)) if n <= TABLE_ROWS else [*range(TABLE_ROWS // 2), -1, *range(n - TABLE_ROWS // 2, n)]
    rows = [[cell(c, i) for c in names] if i >= 0 else ["..."] * len(names) for i in shown]
    widths = [max(len(c), *(len(r[k]) for r in rows)) for k, c in enumerate(names)]
    print("  ".join(c.ljust(w) for c, w in zip(names, widths)).rstrip())
    for r in rows:
        print("  ".join(v.ljust(w) for v, w in zip(r, widths)).rstrip())
    more = f" ({n - TABLE_ROWS} rows not shown)" if n > TABLE_ROWS else ""
    print(f"table not written{more}: --csv FILE keeps every column, --plot FILE draws the figure")


def finish_sweep(result: SweepResult, args: argparse.Namespace, figure: Callable[[], Any]) -> int:
    """Write the table to ``--csv`` and ``figure()`` to ``--plot`` (also after Ctrl-C: the finished points), or
    print it when neither is given; ``EXIT_INTERRUPTED`` with one line on stderr if the sweep was cut short,
    else ``EXIT_OK``."""
    if not args.csv and not args.plot:
        print_table(result)
    if args.csv:
        result.to_csv(created(args.csv))
        print(f"table: {args.csv}")
    if args.plot:
        from ..plotting import save_figure

        print(f"figure: {save_figure(figure(), args.plot, dpi=130)}")
    if result.interrupted:
        done = int(np.sum(result.column("error") != "interrupted"))
        say(f"interrupted: {done} of {len(result)} points finished; wrote them to {written_outputs(args)} "
            "(the others marked error = interrupted)")
        return EXIT_INTERRUPTED
    return EXIT_OK
