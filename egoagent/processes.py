"""What the operating system says of a process: whether a pid still lives, and a wall-clock alarm around a block."""

from __future__ import annotations

import contextlib
import os
import signal
from collections.abc import Callable, Iterator


def pid_alive(pid: int) -> bool:
    """True while process ``pid`` exists (another user's process counts as alive)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@contextlib.contextmanager
def alarm(seconds: float, make_error: Callable[[], BaseException]) -> Iterator[None]:
    """Raise ``make_error()`` in the main thread if the block runs past ``seconds`` of wall-clock time; the
    previous SIGALRM handler is restored on the way out."""

    def fire(signum: int, frame: object) -> None:
        raise make_error()

    old = signal.signal(signal.SIGALRM, fire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
