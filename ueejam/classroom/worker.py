"""A background thread where the newest request wins, for interactive front ends.

:class:`LatestWorker` runs ``job(stop)`` in one thread; a request that a newer one
supersedes is told to stop (``stop()`` returns True) and, if it finishes anyway, its
result is discarded. Plain Python: no widgets, no solver.
"""

from __future__ import annotations

import threading
import traceback
from collections.abc import Callable
from typing import Any


class Superseded(Exception):
    """Raised by a job when its ``stop`` callback says a newer request is waiting."""


class LatestWorker:
    """Run ``job(stop)`` in a background thread; the newest request wins.

    :meth:`submit` raises a generation counter and wakes the thread. The thread always
    runs the newest generation: requests submitted while a job runs collapse into one.
    ``stop()`` returns True once a newer request exists (the job may raise
    :class:`Superseded` then); a job that returns anyway is discarded. Only the result of
    the newest request is passed to ``publish(generation, value)``, called under the
    worker's lock, so a :meth:`submit` (and its ``on_submit``) never interleaves with it.

    Parameters
    ----------
    job : callable
        ``job(stop) -> value``, run in the worker thread.
    publish : callable
        ``publish(generation, value)`` for the result of the newest request.
    on_submit : callable, optional
        ``on_submit(generation)``, called in the submitting thread (e.g. to show "solving").
    """

    def __init__(
        self,
        job: Callable[[Callable[[], bool]], Any],
        publish: Callable[[int, Any], None],
        on_submit: Callable[[int], None] | None = None,
    ):
        self._job, self._publish, self._on_submit = job, publish, on_submit
        self._cond = threading.Condition()
        self._generation = 0  # newest request
        self._taken = 0  # newest request the thread has started
        self._running = False
        self._closed = False
        self.runs = self.published = self.discarded = 0
        self._thread = threading.Thread(target=self._loop, name="ueejam-explorer-worker", daemon=True)
        self._thread.start()

    @property
    def generation(self) -> int:
        """The newest request's number."""
        return self._generation

    @property
    def busy(self) -> bool:
        """True while a request is running or waiting."""
        with self._cond:
            return self._running or self._taken != self._generation

    def submit(self) -> int:
        """Request a new run; returns its generation."""
        with self._cond:
            if self._closed:
                raise RuntimeError("the worker is closed")
            self._generation += 1
            if self._on_submit is not None:
                self._on_submit(self._generation)
            self._cond.notify_all()
            return self._generation

    def wait(self, timeout: float | None = None) -> bool:
        """Block until no request is running or waiting; False if ``timeout`` (s) passed first."""
        with self._cond:
            return self._cond.wait_for(lambda: not self._running and self._taken == self._generation, timeout)

    def close(self) -> None:
        """Stop the thread (a running job is told to stop)."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        if threading.current_thread() is not self._thread:
            self._thread.join(timeout=30)

    def _loop(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._closed or self._taken != self._generation)
                if self._closed:
                    return
                gen = self._taken = self._generation
                self._running = True
                self.runs += 1

            def stop(gen=gen) -> bool:
                return self._closed or self._generation != gen

            try:
                value, stale = self._job(stop), False
            except Superseded:
                value, stale = None, True
            except Exception:  # a bug in the job must not kill the thread: report it, keep serving
                traceback.print_exc()
                value, stale = None, True
            with self._cond:
                self._running = False
                if not stale and not stop():
                    self._publish(gen, value)
                    self.published += 1
                else:
                    self.discarded += 1
                self._cond.notify_all()
