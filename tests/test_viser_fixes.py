"""The workaround of app/dashboard/spine/viser_fixes.py: viser's message buffers get an event whose
set() off the event loop does nothing, while the loop's own set() still wakes a waiter."""

from __future__ import annotations

import asyncio
import threading

from viser.infra._async_message_buffer import AsyncMessageBuffer

from app.dashboard.spine import viser_fixes
from app.dashboard.spine.viser_fixes import LoopOnlyEvent


def test_set_off_the_loop_does_nothing_and_the_loop_set_wakes_the_waiter() -> None:
    async def scenario() -> tuple[bool, bool]:
        loop = asyncio.get_running_loop()
        event = LoopOnlyEvent()
        waiter = asyncio.ensure_future(event.wait())
        await asyncio.sleep(0)  # the waiter is registered: the event is bound to this loop
        thread = threading.Thread(target=event.set)  # a producer thread, as in push()
        thread.start()
        thread.join()
        await asyncio.sleep(0.01)
        woken_by_thread = waiter.done()
        loop.call_soon_threadsafe(event.set)  # what push() schedules next
        await asyncio.wait_for(waiter, 1.0)
        return woken_by_thread, event.is_set()

    out: list[tuple[bool, bool]] = []
    # a loop of its own thread: the test session's main thread may run one (Playwright's)
    runner = threading.Thread(target=lambda: out.append(asyncio.run(scenario())))
    runner.start()
    runner.join(10)
    ((woken_by_thread, is_set),) = out
    assert not woken_by_thread and is_set


def test_install_gives_new_buffers_the_loop_only_event() -> None:
    viser_fixes.install()
    viser_fixes.install()  # idempotent
    loop = asyncio.new_event_loop()
    try:
        buffer = AsyncMessageBuffer(event_loop=loop, persistent_messages=False)
    finally:
        loop.close()
    assert type(buffer.message_event) is LoopOnlyEvent
