"""The data of a convex subproblem as cvxpy Parameters, each with the function that computes it.

A cvxpy problem whose data are :class:`cvxpy.Parameter` objects, and that uses them only
in the ways of cvxpy's "disciplined parametrized programming" (DPP: a parameter may
multiply a variable, never another parameter times a variable), is compiled once; a
new solve with new parameter values then skips the compilation. The subproblem of
(25) changes its data at every SCA step (the expansion point's tangents), so each of
its terms declares here the parameters it needs *and* how their values follow from the
scenario and the expansion point; :meth:`ParameterSet.assign` recomputes them all.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable
from typing import Any

import cvxpy as cp
import numpy as np

from . import compiled_store

#: compute(scenario, point) -> one array, or a tuple of arrays (one per parameter of the group).
Compute = Callable[[Any, Any], Any]


class ParameterSet:
    """cvxpy Parameters grouped with the function that computes their values."""

    def __init__(self) -> None:
        self._groups: list[tuple[Compute, tuple[cp.Parameter, ...]]] = []

    def add(
        self,
        compute: Compute,
        *shapes: tuple[int, ...] | int,
        nonneg: bool | tuple[bool, ...] = False,
        name: str = "",
    ):
        """New parameters of the given shapes whose values are ``compute(scenario, point)``.

        Returns the one parameter, or a tuple of them when several shapes are given (then
        ``compute`` returns a tuple of as many arrays). ``nonneg=True`` (or one flag per
        shape) declares a parameter nonnegative, which DCP needs where it scales a convex term.
        """
        if not shapes:
            raise ValueError("add needs at least one shape")
        flags = nonneg if isinstance(nonneg, tuple) else (nonneg,) * len(shapes)
        params = tuple(
            cp.Parameter(shape, nonneg=flag, name=f"{name}[{k}]" if len(shapes) > 1 else name or None)
            for k, (shape, flag) in enumerate(zip(shapes, flags, strict=True))
        )
        self._groups.append((compute, params))
        return params[0] if len(params) == 1 else params

    def assign(self, scenario, point) -> None:
        """Set every parameter to its value at ``point`` of ``scenario``."""
        for compute, params in self._groups:
            values = compute(scenario, point)
            if len(params) == 1:
                values = (values,)
            for param, value in zip(params, values, strict=True):
                value = np.broadcast_to(np.asarray(value, dtype=float), param.shape)
                if param.is_nonneg() and np.any(value < 0):
                    raise ValueError(f"parameter {param.name()} must be >= 0, got a least value {value.min():.3g}")
                param.value = value

    def __len__(self) -> int:
        return sum(len(params) for _, params in self._groups)


class CompiledCache:
    """A per-process LRU of compiled (parameterised) problems, each thread with entries of its own.

    ``get(key, make)`` returns the object stored under ``key`` for the calling thread, made by
    ``make()`` when there is none; the least recently used entry goes when there are more than
    ``size``. Keying by thread means two threads never set one problem's parameters at once.
    With a ``namespace``, an entry this process does not hold is first looked for on disk,
    and one it makes is kept there for the other processes (``ueejam.compiled_store``);
    ``make`` then returns it compiled.
    """

    def __init__(self, size: int, namespace: str | None = None) -> None:
        if isinstance(size, bool) or not isinstance(size, int) or size < 1:
            raise ValueError(f"size must be an integer >= 1, got {size!r}")
        self.size, self.namespace = size, namespace
        self._entries: OrderedDict = OrderedDict()
        self._lock = threading.Lock()

    def get(self, key, make: Callable[[], Any]):
        """The entry of ``key`` in this thread (loaded or made now if absent), marked as the most recently used."""
        thread_key = (threading.get_ident(), key)
        with self._lock:
            entry = self._entries.pop(thread_key, None)
        if entry is None and self.namespace is not None:
            entry = compiled_store.load(self.namespace, key)
        if entry is None:
            entry = make()
            if self.namespace is not None:
                compiled_store.save(self.namespace, key, entry)
        key = thread_key
        with self._lock:
            self._entries[key] = entry
            while len(self._entries) > self.size:
                self._entries.popitem(last=False)
        return entry

    def clear(self) -> None:
        """Drop every entry (all threads)."""
        with self._lock:
            self._entries.clear()

    def __len__(self) -> int:
        return len(self._entries)
