"""The class server's kernel manager: a kernel handed to a page is safe from the culler until it connects.

``python -m ueejam classroom`` runs Voila with this class as its
``VoilaConfiguration.multi_kernel_manager_class``; Voila builds its pooling manager on top
of it. Only Voila's server process imports this module (it needs jupyter_server).

Why. Voila (0.5) keeps its pre-started kernels away from jupyter_server's idle culler while
they wait in the pool, but a kernel's idle clock runs from its last message: the end of its
pre-run, which can be long before a student arrives. A kernel just handed to a page, whose
websocket is not open yet, has no connection and an old clock, so the next cull pass shuts
it down, and the page waits for its widgets for ever. The more pages open at once, the
longer their websockets take, and the more of them lose their kernel this way (before this
manager: 4 of 10 students, 29 of 30). This manager notes when a kernel leaves the pool and
does not cull it until its page has connected, or :data:`PAGE_CONNECT_S` have passed
(``ClassKernelManager.page_connect_timeout``); from then on it is culled as any other
kernel, after ``cull_idle_timeout`` seconds idle with no page connected.
"""

from __future__ import annotations

from datetime import timedelta

from jupyter_server._tz import utcnow
from jupyter_server.services.kernels.kernelmanager import AsyncMappingKernelManager
from traitlets import Float

#: Seconds a page has, from the moment its kernel leaves the pool, to open its connection to it.
PAGE_CONNECT_S = 300.0


class ClassKernelManager(AsyncMappingKernelManager):
    """jupyter_server's kernel manager; a kernel handed to a page is not culled before the page connects."""

    page_connect_timeout = Float(
        PAGE_CONNECT_S,
        config=True,
        help="Seconds a page has, after Voila hands it a pre-started kernel, to connect to it before the "
        "culler may shut the kernel down (then, as any kernel, after cull_idle_timeout idle without a page).",
    )

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._pooled_before: set[str] = set()
        self._awaiting_page: dict = {}  # kernel id -> when it left the pool, until its page connects

    def pooled_kernels(self) -> set[str]:
        """Ids of the kernels ready in Voila's pools (``_pools`` of Voila's manager, built on this class)."""
        ids = set()
        for pool in getattr(self, "_pools", {}).values():
            for item in pool:
                if item.done() and not item.cancelled() and item.exception() is None:
                    ids.add(item.result()["kernel_id"])
        return ids

    def note_handed_out(self) -> set[str]:
        """Note the kernels that have left the pool since the last call as awaiting their page; returns their ids."""
        pooled = self.pooled_kernels()
        handed_out = {k for k in self._pooled_before - pooled if k in self._kernels}
        now = utcnow()
        for kernel_id in handed_out:
            self._awaiting_page[kernel_id] = now
        self._pooled_before = pooled
        return handed_out

    def awaits_its_page(self, kernel_id: str) -> bool:
        """Whether ``kernel_id`` was handed to a page that has not connected yet, within ``page_connect_timeout``."""
        since = self._awaiting_page.get(kernel_id)
        if since is None:
            return False
        if self._kernel_connections.get(kernel_id, 0) > 0 or kernel_id not in self._kernels:
            del self._awaiting_page[kernel_id]  # connected (or gone): the culler's own rules from now on
            return False
        if utcnow() - since > timedelta(seconds=self.page_connect_timeout):
            del self._awaiting_page[kernel_id]
            self.log.warning("No page connected to kernel %s within %g s", kernel_id, self.page_connect_timeout)
            return False
        return True

    async def cull_kernels(self):
        """A cull pass (jupyter_server's), after noting the kernels handed out since the last pass."""
        handed_out = self.note_handed_out()
        if handed_out:
            self.log.info("Kernels handed to a page since the last cull pass: %s", ", ".join(sorted(handed_out)))
        return await super().cull_kernels()

    async def cull_kernel_if_idle(self, kernel_id: str):
        """jupyter_server's rule, except for a kernel whose page is still loading."""
        if self.awaits_its_page(kernel_id):
            return None
        return await super().cull_kernel_if_idle(kernel_id)
