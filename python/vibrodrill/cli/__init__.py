"""Command line: ``vibrodrill run`` (the paper's case: summary and figure), ``paper`` (the reproduction),
``sweep`` (a bifurcation diagram), ``regime-map`` and ``continue`` (a periodic orbit followed in a parameter).

One module per command, each with ``register(subparsers)`` and ``run(args)``; ``main(argv)`` is the entry point
(``vibrodrill = "vibrodrill.cli:main"``).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .. import __version__
from . import continue_, paper, regime_map, run, sweep

DESCRIPTION = (
    "Simulator of the self-excited percussive-rotary drill: run the paper's case, reproduce the paper's section 4, "
    "sweep a parameter, map the regimes, follow a periodic orbit."
)
#: The sub-commands, in the order ``vibrodrill --help`` lists them.
COMMANDS = (run, paper, sweep, regime_map, continue_)


def build_parser() -> argparse.ArgumentParser:
    """The ``vibrodrill`` parser with every sub-command."""
    ap = argparse.ArgumentParser(prog="vibrodrill", description=DESCRIPTION)
    ap.add_argument("--version", action="version", version=f"vibrodrill {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.register(sub)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; a ``ValueError`` (bad input) prints its message and returns 2."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as e:
        print(f"vibrodrill: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
