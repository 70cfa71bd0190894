"""``emd-lab serve``: the viser dashboard (options in :mod:`app.cli.options.serve`)."""

from __future__ import annotations

import argparse

from app.dashboard.spine.server import serve

__all__ = ["run_serve"]


def run_serve(args: argparse.Namespace) -> int:
    """Run ``emd-lab serve``: serve the dashboard on ``args.host:args.port`` until stopped."""
    return serve(host=args.host, port=args.port)
