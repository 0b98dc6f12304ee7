"""Feedback on a terminal while a step runs longer than a few seconds.

:func:`status_line` shows a label and the elapsed seconds on one line of stderr, redrawn every
second, for a step that has no natural unit of progress (compiling, preparing a model);
:func:`ticking` keeps a tqdm bar's clock moving while its next update is long in coming (the
first chunk of a simulation compiles the kernel). Both draw from a daemon thread and leave
nothing behind when the step is quick.
"""

from __future__ import annotations

import contextlib
import sys
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any, TextIO


@contextlib.contextmanager
def status_line(text: str, on: bool = True, stream: TextIO | None = None,
                every: float = 1.0) -> Iterator[None]:
    """While the block runs, ``text`` and the elapsed seconds on one line of ``stream``
    (default stderr), first after ``every`` s, then every ``every`` s; the line is cleared at
    the end. Nothing is drawn when ``on`` is false or the block ends within ``every`` s.

    >>> import io, time
    >>> out = io.StringIO()
    >>> with status_line("compiling", stream=out, every=0.05):
    ...     time.sleep(0.2)
    >>> "compiling 0 s" in out.getvalue(), out.getvalue().endswith("\\r")
    (True, True)
    >>> out = io.StringIO()
    >>> with status_line("quick", stream=out):
    ...     pass
    >>> out.getvalue()
    ''
    """
    if not on:
        yield
        return
    stream = sys.stderr if stream is None else stream
    start = time.perf_counter()
    drawn = [0]

    def draw() -> None:
        line = f"{text} {time.perf_counter() - start:.0f} s"
        stream.write("\r" + line)
        stream.flush()
        drawn[0] = max(drawn[0], len(line))

    try:
        with _every(every, draw, "status-line"):
            yield
    finally:
        if drawn[0]:
            stream.write("\r" + " " * drawn[0] + "\r")
            stream.flush()


@contextlib.contextmanager
def ticking(bar: Any, every: float = 1.0) -> Iterator[None]:
    """Redraw the tqdm ``bar`` every ``every`` s while the block runs (its elapsed time and
    rate move on between updates); nothing when ``bar`` is ``None``."""
    if bar is None:
        yield
        return
    with _every(every, bar.refresh, "progress-tick"):
        yield


@contextlib.contextmanager
def _every(seconds: float, action: Callable[[], object], name: str) -> Iterator[None]:
    """Call ``action()`` every ``seconds`` s from a daemon thread while the block runs."""
    stop = threading.Event()

    def run() -> None:
        while not stop.wait(seconds):
            action()

    thread = threading.Thread(target=run, name=name, daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()
