#!/usr/bin/env python3
"""Take the README screenshot of the dashboard in headless Debian Chromium.

    .venv/bin/python scripts/screenshot.py [--out assets/dashboard.png] [--width 1600 --height 1000]

Starts ``emd-lab serve`` on a free port, opens the page, waits for the first complete result,
lets the animation run for a moment, pauses it and saves a PNG.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from tests.browser.harness import (  # noqa: E402 - after the path setup
    DashboardPage,
    ServerProcess,
    chromium_available,
    launch_chromium,
)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=REPO / "assets" / "dashboard.png")
    parser.add_argument("--width", type=int, default=1600)
    parser.add_argument("--height", type=int, default=1000)
    parser.add_argument("--play-s", type=float, default=2.5, help="animation time before")
    args = parser.parse_args(argv)
    if not chromium_available():
        print("error: /usr/bin/chromium is missing (apt-get install chromium)", file=sys.stderr)
        return 2
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        server = ServerProcess(Path(tmp) / "server.log")
        try:
            with sync_playwright() as pw:
                browser = launch_chromium(pw)
                context = browser.new_context(viewport={"width": args.width, "height": args.height})
                tab = DashboardPage(context.new_page()).open(server.url, pause=False)
                time.sleep(args.play_s)
                tab.set_playing(False)
                time.sleep(1.0)
                tab.close_notifications()
                args.out.parent.mkdir(parents=True, exist_ok=True)
                tab.page.screenshot(path=str(args.out))
                browser.close()
        finally:
            server.stop()
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
