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
    for command_parser in sub.choices.values():
        # SUPPRESS: absent unless given after the command, so it does not reset a --debug given before it
        command_parser.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=_DEBUG_HELP)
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
