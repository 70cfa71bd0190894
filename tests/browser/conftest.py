"""Fixtures of the browser tests: one dashboard server process and one headless Chromium.

Tests marked ``browser`` need Debian's Chromium at /usr/bin/chromium (``.ci/run`` installs it).
Without it they are skipped with the reason — except under ``CI=true``, where they fail.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from typing import Any

import pytest

from tests.browser.harness import CHROMIUM, DashboardPage, ServerProcess, chromium_available


def _in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


def require_chromium() -> None:
    """Skip (locally) or fail (CI) when Chromium is missing."""
    if chromium_available():
        return
    reason = f"Chromium not found at {CHROMIUM} (install it: apt-get install chromium)"
    if _in_ci():
        pytest.fail(f"{reason}; browser tests must run in CI", pytrace=False)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def dashboard_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ServerProcess]:
    """``emd-lab serve`` on a free port for the whole test session; its log is kept."""
    server = ServerProcess(tmp_path_factory.mktemp("dashboard") / "server.log")
    try:
        yield server
    finally:
        server.stop()


@pytest.fixture(scope="session")
def chromium() -> Iterator[Any]:
    """Headless Debian Chromium (skipped / failed without it, see the module doc)."""
    require_chromium()
    from playwright.sync_api import sync_playwright

    from tests.browser.harness import launch_chromium

    with sync_playwright() as playwright:
        browser = launch_chromium(playwright)
        try:
            yield browser
        finally:
            browser.close()


@pytest.fixture
def open_dashboard(
    chromium: Any, dashboard_server: ServerProcess
) -> Iterator[Callable[[], DashboardPage]]:
    """Factory of dashboard tabs (each its own browser context); closes them afterwards and
    fails the test on any JavaScript error in a page."""
    contexts: list[Any] = []
    pages: list[DashboardPage] = []

    def make() -> DashboardPage:
        context = chromium.new_context(viewport={"width": 1600, "height": 1000})
        contexts.append(context)
        page = DashboardPage(context.new_page())
        pages.append(page)
        return page.open(dashboard_server.url)

    yield make
    for context in contexts:
        context.close()
    errors = [e for p in pages for e in p.errors]
    assert not errors, f"JavaScript errors in the page: {errors}"


@pytest.fixture(scope="module")
def shared_tab(chromium: Any, dashboard_server: ServerProcess) -> Iterator[DashboardPage]:
    """One dashboard tab shared by the tests of a module (page loads cost ~5 s)."""
    context = chromium.new_context(viewport={"width": 1600, "height": 1000})
    page = DashboardPage(context.new_page()).open(dashboard_server.url)
    yield page
    context.close()
    assert not page.errors, f"JavaScript errors in the page: {page.errors}"
