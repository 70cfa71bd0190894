"""A workaround for a thread-safety bug of viser's message buffer (viser 1.x).

``AsyncMessageBuffer.push`` — called by every handle update, from any thread — calls
``message_event.set()`` on the thread that pushes, and then again on the event loop
(``call_soon_threadsafe``, or at the end of an atomic block). ``asyncio.Event.set`` walks the
event's waiters, which the event loop adds and removes meanwhile: with many tabs updating at
once a push failed with ``RuntimeError: deque mutated during iteration`` (seen in the 12-tab
soak test), and the tab's recompute with it. :func:`install` gives every buffer made after it
an event whose ``set`` is a no-op off its event loop: the loop's own ``set``, which every push
schedules, wakes the sender as before. Nothing in viser reads the event's flag synchronously.
"""

from __future__ import annotations

import asyncio
from typing import Any

from viser.infra import _async_message_buffer

__all__ = ["LoopOnlyEvent", "install"]


class LoopOnlyEvent(asyncio.Event):
    """An ``asyncio.Event`` whose :meth:`set` acts only on the thread of a running loop (the
    event's own, once a waiter bound it); elsewhere it does nothing."""

    def set(self) -> None:
        try:
            running = asyncio.get_running_loop()
        except RuntimeError:
            return  # a producer thread: the loop's scheduled set() wakes the waiters
        bound = getattr(self, "_loop", None)
        if bound is None or bound is running:
            super().set()


_installed = False


def install() -> None:
    """Make every viser message buffer created from now on use a :class:`LoopOnlyEvent`
    (idempotent)."""
    global _installed
    if _installed:
        return
    cls = _async_message_buffer.AsyncMessageBuffer
    original = cls.__init__

    def init_with_loop_only_event(self: Any, *args: Any, **kwargs: Any) -> None:
        original(self, *args, **kwargs)
        self.message_event = LoopOnlyEvent()

    cls.__init__ = init_with_loop_only_event  # type: ignore[method-assign]
    _installed = True
