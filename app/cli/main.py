"""The ``emd-lab`` command: ``freq``, ``sim``, ``reproduce``, ``explore`` and ``serve`` (the
default).

Bad input ends with exit status 2 and one line on stderr naming what is wrong; never a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from app.cli import explore, freq, reproduce, sim
from app.cli.common import EXIT_USAGE, Parser, UsageError

__all__ = ["main", "build_parser"]


def build_parser() -> argparse.ArgumentParser:
    """The ``emd-lab`` argument parser (every option documented in ``--help``)."""
    parser = Parser(
        prog="emd-lab",
        description="EMD Suspension Lab: quarter car with an energy-harvesting electromagnetic "
        "damper. Without a command, starts the dashboard (same as 'emd-lab serve').",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    freq.register(sub)
    serve = sub.add_parser(
        "serve",
        help="start the interactive dashboard (default command)",
        description="Start the viser dashboard and print its URL.",
    )
    serve.add_argument(
        "--host",
        default="127.0.0.1",
        help="interface to listen on (default 127.0.0.1; 0.0.0.0 for all interfaces)",
    )
    serve.add_argument(
        "--port", type=int, default=8080, help="TCP port (default 8080; taken = error)"
    )
    serve.set_defaults(handler=_run_serve)
    sim.register(sub)
    reproduce.register(sub)
    explore.register(sub)
    return parser


def _run_serve(args: argparse.Namespace) -> int:
    # Imported here: viser and the dashboard take ~1 s to import, the other commands need neither.
    from app.dashboard.server import serve

    return serve(host=args.host, port=args.port)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``emd-lab`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        args = parser.parse_args(["serve"])
    try:
        return int(args.handler(args))
    except UsageError as exc:
        print(f"emd-lab {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
