"""Solves across the kernels of a class: at most one per CPU core at a time, first come first served.

Every student of a class has a kernel of their own (a separate process), and every
change re-solves. Left alone, 30 kernels solving at once on 2 cores all slow down
together, and the student who asked first waits as long as the one who asked last. The
policy, across every process that shares one queue directory:

- at most ``slots`` solves run at a time (default: the number of CPU cores), one per
  slot, each slot a file lock (``slot-<k>.lock``, ``fcntl.flock``);
- the others wait in the order they asked: a waiter takes a ticket (an empty file named
  by the time it asked, its process id and its student), and only the ``slots`` oldest
  live tickets may take a free slot;
- a newer change from the same student supersedes their older queued one and keeps its
  place: the ticket belongs to the student (one :class:`Turn`), not to the request, so
  a student who changes a slider while queued is not sent to the back of the queue;
- a ticket whose process has died is removed by the next waiter, and a slot held by a
  dead process is released by the operating system with its lock.

A waiting student is told their place (``on_wait(ahead)``, the number of students
waiting before them) so the widget can show "queued". Nothing else is shared: what is solved and shown
stays in each kernel.
"""

from __future__ import annotations

import fcntl
import os
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from itertools import count
from pathlib import Path

#: Seconds between two looks at the queue while waiting (the latency a free slot may go unused).
POLL_S = 0.05
_TICKET_SUFFIX = ".ticket"
_turn_ids = count(1)


def default_slots() -> int:
    """One solve per CPU core this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process: alive
        return True
    return True


class SolveQueue:
    """The class's solve slots and its queue of waiting students, kept in ``directory``.

    Parameters
    ----------
    directory : path
        Shared by every process of the class; created if missing. Each process only
        creates and removes its own files there.
    slots : int, optional
        Solves allowed at a time (default :func:`default_slots`).
    """

    def __init__(self, directory: str | Path, slots: int | None = None):
        if slots is None:
            slots = default_slots()
        if isinstance(slots, bool) or not isinstance(slots, int) or slots < 1:
            raise ValueError(f"slots must be an integer >= 1, got {slots!r}")
        self.directory = Path(directory)
        self.directory.mkdir(mode=0o700, parents=True, exist_ok=True)
        self.slots = slots

    def turn(self) -> Turn:
        """A new student's place in the queue (one per explorer)."""
        return Turn(self)

    def tickets(self) -> list[Path]:
        """The live tickets, oldest first (tickets of dead processes are removed on the way)."""
        live = []
        for path in sorted(self.directory.glob(f"*{_TICKET_SUFFIX}")):
            try:
                pid = int(path.name.split("-")[1])
            except (IndexError, ValueError):
                continue  # not a ticket of ours
            if _alive(pid):
                live.append(path)
            else:
                path.unlink(missing_ok=True)
        return live

    def _try_slot(self) -> int | None:
        """A file descriptor holding a free slot's lock, or None if every slot is taken."""
        for k in range(self.slots):
            fd = os.open(self.directory / f"slot-{k}.lock", os.O_RDWR | os.O_CREAT, 0o600)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                os.close(fd)
                continue
            return fd
        return None


class Turn:
    """One student's place in a :class:`SolveQueue`, kept across their superseded requests."""

    def __init__(self, queue: SolveQueue):
        self.queue = queue
        self._id = next(_turn_ids)
        self._ticket: Path | None = None
        self._lock = threading.Lock()
        #: Seconds the last granted :meth:`hold` waited for its slot.
        self.last_wait_s = 0.0

    @property
    def queued(self) -> bool:
        """True while this student holds a ticket (waiting, or superseded while waiting)."""
        return self._ticket is not None

    def _take_ticket(self) -> Path:
        if self._ticket is None:
            name = f"{time.time_ns():020d}-{os.getpid()}-{self._id}{_TICKET_SUFFIX}"
            path = self.queue.directory / name
            path.touch(mode=0o600)
            self._ticket = path
        return self._ticket

    def leave(self) -> None:
        """Give up the place in the queue (after a request that needs no solve, or on close)."""
        with self._lock:
            if self._ticket is not None:
                self._ticket.unlink(missing_ok=True)
                self._ticket = None

    @contextmanager
    def hold(
        self, stop: Callable[[], bool] = lambda: False, on_wait: Callable[[int | None], None] | None = None
    ) -> Iterator[bool]:
        """Wait for a slot in turn, hold it for the ``with`` block, then free it.

        Parameters
        ----------
        stop : callable
            Polled while waiting; once it returns True the wait ends without a slot and
            the ticket is kept for this student's next request.
        on_wait : callable, optional
            ``on_wait(ahead)`` when this student has to wait, and again whenever
            ``ahead``, the number of students waiting before them, changes (0: next);
            ``on_wait(None)`` once a slot is granted after a wait.

        Yields
        ------
        bool
            True with a slot held; False when ``stop`` ended the wait (the block should
            not solve then).
        """
        with self._lock:
            t0 = time.perf_counter()
            ticket = self._take_ticket()
            fd, told = None, None
            while True:
                if stop():
                    break
                live = self.queue.tickets()
                if ticket not in live:  # removed by hand: put it back, in its old place
                    ticket.touch(mode=0o600)
                    live = self.queue.tickets()
                place = live.index(ticket)
                if place < self.queue.slots:
                    fd = self.queue._try_slot()
                    if fd is not None:
                        break
                if on_wait is not None and place != told:
                    on_wait(place)
                    told = place
                time.sleep(POLL_S)
            if fd is None:
                granted = False
            else:
                ticket.unlink(missing_ok=True)
                self._ticket = None
                self.last_wait_s = time.perf_counter() - t0
                granted = True
                if on_wait is not None and told is not None:
                    on_wait(None)
        try:
            yield granted
        finally:
            if fd is not None:
                fcntl.flock(fd, fcntl.LOCK_UN)
                os.close(fd)
