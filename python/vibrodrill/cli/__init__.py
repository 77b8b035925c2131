"""Command line: ``vibrodrill run`` (the paper's case: summary and figure), ``paper`` (the reproduction),
``sweep`` (a bifurcation diagram), ``regime-map``, ``continue`` (a periodic orbit followed in a parameter) and
``atlas`` (the design atlas of the mass and frequency ratios).

One module per command, each with ``register(subparsers)`` and ``run(args)``; ``main(argv)`` is the entry point
(``vibrodrill = "vibrodrill.cli:main"``). What a user sees when something goes wrong is decided here, once: a user
error (bad input, an output path that cannot be written) is one line on stderr and exit status 2, a run that
fails (a solver error, a budget) one line and 1, Ctrl-C 130, a warning one line; ``--debug`` shows the traceback
instead.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import textwrap
import warnings
from collections.abc import Iterator, Sequence
from typing import Any, NoReturn, TextIO

from .._core import IntegrationError
from .._support.checks import ArgumentTypeError
from .._version import __version__
from . import atlas, continue_, paper, regime_map, run, sweep
from ._common import EXIT_FAILURE, EXIT_INTERRUPTED, EXIT_USAGE, say

DESCRIPTION = (
    "Simulator of the self-excited percussive-rotary drill: run the paper's case, reproduce the paper's section 4, "
    "sweep a parameter, map the regimes, follow a periodic orbit, draw the design atlas."
)
#: The sub-commands, in the order ``vibrodrill --help`` lists them.
COMMANDS = (run, paper, sweep, regime_map, continue_, atlas)
#: The examples at the end of each command's ``--help``, with what each took here (2 cores, shared).
EXAMPLES: dict[str, tuple[str, ...]] = {
    "run": (
        "vibrodrill run --out results                          # the paper's case, 60 s, with its figure (~8 s)",
        "vibrodrill run --no-impact --t-end 30 --out no_impact # eq 5's system alone",
        "vibrodrill run --set beta=0.6 --set frequency_ratio=0.75 --set gap=0.02 --set v_cr=3 --out cycle",
        "                                                      # the README's stable limit cycle",
    ),
    "paper": (
        "vibrodrill paper --out paper                          # every figure and REPRODUCTION.md (~20 s)",
        "vibrodrill paper --quick --out paper_quick            # 12-s scenes: a smoke test",
    ),
    "sweep": (
        "vibrodrill sweep m2 50 150 --n 21 --t-end 30          # the table on stdout (~2 s)",
        "vibrodrill sweep beta 0.2 0.8 --n 31 --hold frequency_ratio --csv beta.csv --plot beta.png",
        "vibrodrill sweep v_cr 1 4 --n 61 --warm-start --direction both --plot v_cr.png",
    ),
    "regime-map": (
        "vibrodrill regime-map --n 10 10 --t-end 30 --plot map.png   # 100 cells (~9 s)",
        "vibrodrill regime-map --beta 0.25 0.4 --ratio 0.75 0.8 --n 8 8 --csv box.csv",
    ),
    "continue": (
        "vibrodrill continue gap 0.02 0.025 --set beta=0.6 --set frequency_ratio=0.75 --set v_cr=3 --n 6 \\",
        "    --plot gap.png                                    # the README cycle, period doubling near 0.0235 (~3 s)",
        "vibrodrill continue mu 0.72 0.8 --method arclength --set gap=0.01 --set c0=60000 --plot fold.png",
        "                                                      # through a fold, located (~5 s)",
    ),
    "atlas": (
        "vibrodrill atlas --n 6 5 --t-end 20 --no-boundaries --out atlas_small   # a coarse atlas (~7 s)",
        "vibrodrill atlas --out atlas                          # the full atlas, 19 x 17 cells (minutes)",
    ),
}
_DEBUG_HELP = "on an error, show the Python traceback instead of the one-line message"


class _Parser(argparse.ArgumentParser):
    """argparse with its usage errors on one line (argparse prints the whole usage first)."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``vibrodrill`` parser with every sub-command; ``--debug`` before or after the command."""
    ap = _Parser(prog="vibrodrill", description=DESCRIPTION)
    ap.add_argument("--version", action="version", version=f"vibrodrill {__version__}")
    ap.add_argument("--debug", action="store_true", help=_DEBUG_HELP)
    sub = ap.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.register(sub)
    for name, command_parser in sub.choices.items():
        # SUPPRESS: absent unless given after the command, so it does not reset a --debug given before it
        command_parser.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=_DEBUG_HELP)
        command_parser.formatter_class = argparse.RawDescriptionHelpFormatter
        command_parser.description = textwrap.fill(command_parser.description or "", 100)
        command_parser.epilog = "examples:\n" + "\n".join(f"  {line}" for line in EXAMPLES[name])
    return ap


@contextlib.contextmanager
def _one_line_warnings(stream: TextIO | None = None) -> Iterator[None]:
    """Warnings shown as ``vibrodrill: warning: <message>`` (not file:line and the source line)."""

    def show(message: Warning | str, category: type[Warning], filename: str, lineno: int, file: Any = None,
             line: str | None = None) -> None:
        print(f"vibrodrill: warning: {message}", file=stream if stream is not None else sys.stderr, flush=True)

    with warnings.catch_warnings():
        warnings.showwarning = show
        yield


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command and return its exit status: 0, 1 (the run failed), 2 (a user error), 130 (Ctrl-C)."""
    args = build_parser().parse_args(argv)
    args.debug = bool(getattr(args, "debug", False))
    if args.debug:
        return int(args.func(args))
    with _one_line_warnings():
        try:
            return int(args.func(args))
        except KeyboardInterrupt:
            say("interrupted")
            return EXIT_INTERRUPTED
        except (ValueError, ArgumentTypeError) as e:  # bad input: the message names the argument, its value and
            # the valid range (or the type it must have)
            say(f"error: {e}")
            return EXIT_USAGE
        except IntegrationError as e:
            say(f"run failed: {type(e).__name__}: {e}")
            return EXIT_FAILURE
        except (OSError, ImportError) as e:  # a disk full after the checks, a missing optional package
            say(f"error: {e}")
            return EXIT_FAILURE
        except Exception as e:
            say(f"internal error: {type(e).__name__}: {e} (run with --debug for the traceback, and please report it)")
            return EXIT_FAILURE


if __name__ == "__main__":
    sys.exit(main())
