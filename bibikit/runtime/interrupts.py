"""Ctrl-C and SIGTERM land between control periods, never inside a half-written recording.

A KeyboardInterrupt raised by the default handler can arrive in the middle of the MCAP
writer's bookkeeping and leave a chunk the file can no longer be finished with. While a run
steps, the first SIGINT or SIGTERM is only noted; the loop checks for it after each period and
stops there, cleanly. A second signal stops at once.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from types import FrameType

HELD = (signal.SIGINT, signal.SIGTERM)


@contextmanager
def deferred_interrupts() -> Iterator[Callable[[], bool]]:
    """Hold SIGINT and SIGTERM for the block; yields a function telling whether one came.

    Outside the main thread (where Python cannot install handlers) nothing is held.
    """
    if threading.current_thread() is not threading.main_thread():
        yield lambda: False
        return
    received: list[int] = []

    def hold(signum: int, frame: FrameType | None) -> None:
        if received:
            raise KeyboardInterrupt
        received.append(signum)

    previous = {number: signal.signal(number, hold) for number in HELD}
    try:
        yield lambda: bool(received)
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
