"""The one wait of the tests: poll a condition until it holds or a deadline passes.

A test that waits for another thread, process or the browser calls :func:`wait_until` instead
of writing its own loop of sleeps: the wait ends as soon as the condition holds, and a timeout
fails with the message and what the condition last returned.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TypeVar

__all__ = ["wait_until"]

T = TypeVar("T")


def wait_until(
    predicate: Callable[[], T], timeout_s: float, message: str, interval_s: float = 0.02
) -> T:
    """Call ``predicate`` every ``interval_s`` [s] until it returns a truthy value, and return it.

    Raises
    ------
    AssertionError
        If ``predicate`` is still falsy after ``timeout_s`` [s]: "timed out after … waiting for
        ``message``", with the last value it returned.
    """
    deadline = time.monotonic() + timeout_s
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() >= deadline:
            raise AssertionError(
                f"timed out after {timeout_s:g} s waiting for {message} (last saw {value!r})"
            )
        time.sleep(interval_s)
