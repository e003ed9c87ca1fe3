"""The class server's kernel manager: every page load gets a kernel, or is told at once that the class is full.

``python -m ueejam classroom`` runs Voila with :class:`ClassKernelManager` as its
``VoilaConfiguration.multi_kernel_manager_class``; Voila builds its pooling manager
(``VoilaKernelManager``) on top of it. Only Voila's server process imports this module
(it needs jupyter_server). What it adds to Voila (0.5) and jupyter_server:

- **The pool is refilled as it is used.** Voila starts the pool (the class and a few
  spares) before the class. From then on it keeps ``spare_kernels`` ready: each kernel a
  page takes is replaced ``fill_delay`` s later, at the normal priority (a refill at a
  lower one would starve while the class keeps the cores busy, and so would the pages
  that need it). Reloads, second tabs and late arrivals all take kernels, so without
  refills every page load after the spares would wait for ever.
- **A memory limit.** At most ``max_kernels`` kernels run (set by
  :class:`ueejam.classroom.server.ServerSettings` from the machine's memory and the
  measured size of a kernel). A page load that finds no kernel ready and no room for one gets
  Voila's error page at once, "503: the class is full: ...", and the server's log a
  warning with the same words; a refill that finds no room is not started (it is tried
  again at each cull pass).
- **A reloaded tab gets its own kernel back.** The page keeps its kernel's id in its
  address (``?ueejam-kernel=<id>``, set by the class's template), so a reload asks for it:
  a kernel whose page left, within ``disconnect_grace`` s, is handed back with the page it
  was rendered into (the widgets then show the state the student left). A reload costs no
  kernel start and no refill, and the student keeps their settings. A second tab (its
  first page still connected) and a kernel already gone get a kernel from the pool.
- **The kernel of a closed tab is freed promptly.** A kernel whose page had connected and
  whose last websocket closed is shut down ``disconnect_grace`` s later unless a page
  reconnects (jupyter_server's own culler would wait ``cull_idle_timeout``). The page's
  "shut my kernel down" request on unload is held for that grace too (for a reload);
  the kernel of a page that never connected is shut down at once.
- **A kernel handed to a page is safe until the page connects.** Voila keeps its pool's
  kernels from jupyter_server's idle culler, but a kernel's idle clock runs from its last
  message, the end of its pre-run, which can be long before a student arrives: a kernel
  just handed to a page whose websocket is not open yet would be culled and the page
  would wait for its widgets for ever (``python -m benchmarks classroom`` counts such pages
  as errors). A kernel
  that left the pool is not culled until its page has connected, or
  ``page_connect_timeout`` (:data:`PAGE_CONNECT_S`) s have passed.

Voila's own methods (``fill_if_needed``, ``get_rendered_notebook``) are defined on the
class Voila derives from this one, so this manager wraps them on its instance
(:meth:`ClassKernelManager._wrap_voila_pool`).
"""

from __future__ import annotations

import asyncio
import weakref
from datetime import timedelta
from urllib.parse import parse_qs, urlsplit

from jupyter_server._tz import utcnow
from jupyter_server.services.kernels.kernelmanager import AsyncMappingKernelManager
from tornado.web import HTTPError
from traitlets import Float, Int
from voila.utils import ENV_VARIABLE

#: Seconds a page has, from the moment its kernel leaves the pool, to open its connection to it.
PAGE_CONNECT_S = 300.0
#: The words that begin what a page and the log say when no kernel can be started.
CLASS_FULL = "the class is full"
#: The query parameter in which a page keeps its kernel's id (set by the class's template), so that
#: a reload asks for its own kernel back.
KERNEL_PARAMETER = "ueejam-kernel"


class ClassFull(HTTPError):
    """No kernel is ready and the memory limit allows no other: Voila's error page shows the message."""

    def __init__(self, message: str):
        super().__init__(503, message.replace("%", "%%"), reason=message)


class ClassKernelManager(AsyncMappingKernelManager):
    """jupyter_server's kernel manager with a refilled pool, a kernel limit and prompt culling (see the module)."""

    page_connect_timeout = Float(
        PAGE_CONNECT_S,
        config=True,
        help="Seconds a page has, after Voila hands it a pre-started kernel, to connect to it before the "
        "culler may shut the kernel down (then, as any kernel, after cull_idle_timeout idle without a page).",
    )
    max_kernels = Int(0, config=True, help="Kernels at most (the memory limit); 0: no limit.")
    memory_limit_gb = Float(0.0, config=True, help="The memory limit (GB) max_kernels comes from, for the message.")
    spare_kernels = Int(
        -1, config=True, help="Kernels kept ready once the pool has started (-1: the pool's size, Voila's rule)."
    )
    disconnect_grace = Float(
        10.0,
        config=True,
        help="Seconds a kernel whose page had connected may stay without a connection before it is shut "
        "down (0: only jupyter_server's idle culler).",
    )

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._pooled_before: set[str] = set()
        self._awaiting_page: dict = {}  # kernel id -> when it left the pool, until its page connects
        self._connected_once: set[str] = set()  # kernels a page has connected to
        self._disconnected_at: dict = {}  # kernel id -> when its last connection closed
        self._starting = 0  # kernels being started now (not in _kernels yet)
        self._initial_pool: int | None = None  # the pool's size before the class (the first fill)
        self._watched: weakref.WeakSet = weakref.WeakSet()  # pool tasks whose failure is logged
        self._pages: dict[str, str] = {}  # kernel id -> the page it was rendered into, for a reload
        self._stopping = False  # the server is shutting every kernel down
        if hasattr(type(self), "get_rendered_notebook"):  # Voila's pooling manager, built on this class
            self._wrap_voila_pool()

    # ------------------------------------------------------------------ the limit
    def kernel_count(self) -> int:
        """Kernels running or starting."""
        return len(self._kernels) + self._starting

    def is_full(self) -> bool:
        """Whether ``max_kernels`` kernels run or start already."""
        return 0 < self.max_kernels <= self.kernel_count()

    def full_message(self) -> str:
        """What a page and the log say when the class is full."""
        limit = f" ({self.memory_limit_gb:.1f} GB)" if self.memory_limit_gb > 0 else ""
        return (
            f"{CLASS_FULL}: this server runs {self.kernel_count()} kernels, as many as its memory limit{limit} "
            "allows, and none is free. Close another tab of this app, or try again in a minute: "
            "a closed tab's kernel is freed within seconds."
        )

    async def start_kernel(self, *args, **kwargs):
        """jupyter_server's start, within ``max_kernels`` (see the module)."""
        if self.is_full():
            message = self.full_message()
            self.log.warning(message)
            raise ClassFull(message)
        self._starting += 1
        try:
            return await super().start_kernel(*args, **kwargs)
        finally:
            self._starting -= 1

    # ------------------------------------------------------------------ Voila's pool, wrapped
    def _wrap_voila_pool(self) -> None:
        voila_fill, voila_get = self.fill_if_needed, self.get_rendered_notebook

        def fill_if_needed(delay=None, notebook_name=None, **kwargs) -> None:
            if self._initial_pool is not None and self.is_full():
                self.log.warning("%s: the pool of %s is not refilled for now", self.full_message(), notebook_name)
                return
            voila_fill(delay=delay, notebook_name=notebook_name, **kwargs)
            self._watch_pools()
            if self._initial_pool is None:  # Voila's first fill: the class's pool; from now on, the spares
                self._initial_pool = sum(len(p) for p in self._pools.values())
                if self.spare_kernels >= 0:
                    config = dict(self.kernel_pools_config)
                    config["default"] = {**config.get("default", {}), "pool_size": self.spare_kernels}
                    self.kernel_pools_config = config

        async def get_rendered_notebook(notebook_name, *args, **kwargs):
            request = kwargs.get("extra_kernel_env_variables", {})  # Voila's handler passes the page's address
            asked = requested_kernel(request.get(ENV_VARIABLE.VOILA_REQUEST_URL, ""))
            if asked is not None and self.can_hand_back(asked):
                return self._hand_back(asked)
            pool = self._pools.setdefault(notebook_name, [])
            pool[:] = [t for t in pool if not (t.done() and (t.cancelled() or t.exception() is not None))]
            ready = [t for t in pool if t.done()]
            if ready:
                pool.remove(ready[0])
                pool.insert(0, ready[0])  # a ready kernel first, not one still starting
            else:
                if self.is_full():
                    message = self.full_message()
                    self.log.warning(message)
                    raise ClassFull(message)
                if not pool:
                    self._fill_one(voila_fill, notebook_name)
            render_task, rendered_cache, kernel_id = await voila_get(notebook_name, *args, **kwargs)
            # safe from the culler until its page connects: a refill handed out between two cull passes
            # is never seen in the pool by note_handed_out, and would be culled under a page still loading
            self._awaiting_page.setdefault(kernel_id, utcnow())
            return asyncio.ensure_future(self._recorded(kernel_id, render_task)), rendered_cache, kernel_id

        self.fill_if_needed, self.get_rendered_notebook = fill_if_needed, get_rendered_notebook

    def _fill_one(self, voila_fill, notebook_name: str) -> None:
        """One kernel into the empty pool of ``notebook_name`` for the page asking, whatever the spares'
        number (Voila fills up to it, and a hub student's server keeps none)."""
        config = self.kernel_pools_config
        default = config.get("default", {})
        if default.get("pool_size", 1) < 1:
            self.kernel_pools_config = {**config, "default": {**default, "pool_size": 1}}
        try:
            voila_fill(delay=0, notebook_name=notebook_name)
        finally:
            self.kernel_pools_config = config
        self._watch_pools()

    async def _recorded(self, kernel_id: str, render_task: asyncio.Task):
        """Voila's render task, unchanged for its page, keeping the whole page for a reload."""
        rendered, rendering = await render_task
        pieces = list(rendered)  # every snippet so far (Voila's page has sent the cached ones already)

        async def rest():
            async for snippet, cell in rendering:
                pieces.append(snippet)
                yield snippet, cell
            if kernel_id in self._kernels:
                self._pages[kernel_id] = "".join(pieces)

        return rendered, rest()

    def can_hand_back(self, kernel_id: str) -> bool:
        """Whether ``kernel_id`` can go back to a reloaded page: alive, its whole page kept, its page gone."""
        # _disconnected_at: a page connected, then left, and none connected or took the kernel back since
        return kernel_id in self._pages and kernel_id in self._kernels and kernel_id in self._disconnected_at

    def _hand_back(self, kernel_id: str):
        """Voila's (render task, rendered cells, kernel id) for a reload: the kept page, at once."""
        del self._disconnected_at[kernel_id]  # taken: not culled as a page that left, nor handed back twice
        self._awaiting_page[kernel_id] = utcnow()
        self.log.info("Kernel %s handed back to its reloaded page", kernel_id)

        async def nothing_more():
            return
            yield

        done = asyncio.get_running_loop().create_future()
        done.set_result(([self._pages[kernel_id]], nothing_more()))
        return done, [], kernel_id

    async def shutdown_kernel(self, kernel_id, *args, **kwargs):
        """jupyter_server's shutdown; a page's own request (on unload) waits ``disconnect_grace``, for a reload."""
        if not self._stopping and self._page_may_return(kernel_id):
            self.log.info(
                "Kernel %s: its page asks for a shutdown; kept %g s for a reload", kernel_id, self.disconnect_grace
            )
            return None
        self._forget(kernel_id)
        return await super().shutdown_kernel(kernel_id, *args, **kwargs)

    async def shutdown_all(self, *args, **kwargs):
        """jupyter_server's, for every kernel at once (the server stops)."""
        self._stopping = True
        return await super().shutdown_all(*args, **kwargs)

    def _page_may_return(self, kernel_id: str) -> bool:
        """A page connected to ``kernel_id`` and is still connected, or left less than the grace ago."""
        if self.disconnect_grace <= 0 or kernel_id not in self._connected_once or kernel_id not in self._pages:
            return False
        return not self.page_left(kernel_id)

    def _watch_pools(self) -> None:
        for pool in self._pools.values():
            for task in pool:
                if task not in self._watched:
                    self._watched.add(task)
                    task.add_done_callback(self._retrieve)

    def _retrieve(self, task: asyncio.Task) -> None:
        """A pool task's failure is the page's (or the next refill's) business, not an unretrieved exception."""
        if not task.cancelled() and task.exception() is not None and not isinstance(task.exception(), ClassFull):
            self.log.warning("A pool kernel failed to start: %r", task.exception())

    def _top_up(self) -> None:
        """Refill the pools a full class left short, if there is room now."""
        if self._initial_pool is None or not hasattr(self, "_pools"):
            return
        target = self.spare_kernels
        for name, pool in list(self._pools.items()):
            if 0 <= len(pool) < target and not self.is_full():
                self.fill_if_needed(notebook_name=name)

    # ------------------------------------------------------------------ connections and culling
    def notify_connect(self, kernel_id):
        """jupyter_server's count of a kernel's connections; notes that a page connected."""
        super().notify_connect(kernel_id)
        self._connected_once.add(kernel_id)
        self._disconnected_at.pop(kernel_id, None)
        self._awaiting_page.pop(kernel_id, None)  # its page came: the culler's own rules from now on

    def notify_disconnect(self, kernel_id):
        """jupyter_server's count of a kernel's connections; notes when the last one closed."""
        super().notify_disconnect(kernel_id)
        if self._kernel_connections.get(kernel_id, 0) <= 0 and kernel_id in self._connected_once:
            self._disconnected_at[kernel_id] = utcnow()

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
        handed_out = {k for k in self._pooled_before - pooled if k in self._kernels and k not in self._connected_once}
        now = utcnow()
        for kernel_id in handed_out:
            self._awaiting_page[kernel_id] = now
        self._pooled_before = pooled
        return handed_out

    def awaits_its_page(self, kernel_id: str) -> bool:
        """Whether ``kernel_id`` was handed to a page that has not connected yet, within ``page_connect_timeout``."""
        since = self._awaiting_page.get(kernel_id)  # cleared when a page connects (notify_connect)
        if since is None:
            return False
        if kernel_id not in self._kernels:
            del self._awaiting_page[kernel_id]  # gone
            return False
        if utcnow() - since > timedelta(seconds=self.page_connect_timeout):
            del self._awaiting_page[kernel_id]
            self.log.warning("No page connected to kernel %s within %g s", kernel_id, self.page_connect_timeout)
            return False
        return True

    def page_left(self, kernel_id: str) -> bool:
        """Whether ``kernel_id``'s page connected, then left, more than ``disconnect_grace`` s ago."""
        since = self._disconnected_at.get(kernel_id)
        return (
            self.disconnect_grace > 0
            and since is not None
            and self._kernel_connections.get(kernel_id, 0) <= 0
            and utcnow() - since > timedelta(seconds=self.disconnect_grace)
        )

    async def cull_kernels(self):
        """A cull pass (jupyter_server's), after noting the kernels handed out; then the pools are topped up."""
        handed_out = self.note_handed_out()
        if handed_out:
            self.log.info("Kernels handed to a page since the last cull pass: %s", ", ".join(sorted(handed_out)))
        out = await super().cull_kernels()
        self._top_up()
        return out

    async def cull_kernel_if_idle(self, kernel_id: str):
        """jupyter_server's rule, except for a kernel whose page is still loading, and a page that left."""
        if kernel_id not in self._kernels:  # shut down during this pass (a page's unload beacon): nothing to cull
            self._forget(kernel_id)
            return None
        if self.awaits_its_page(kernel_id):
            return None
        if self.page_left(kernel_id):
            self.log.info(
                "Shutting down kernel %s: its page left more than %g s ago and did not reconnect",
                kernel_id,
                self.disconnect_grace,
            )
            await self.shutdown_kernel(kernel_id)  # past the grace: for good (and forgotten there)
            return None
        return await super().cull_kernel_if_idle(kernel_id)

    def _forget(self, kernel_id: str) -> None:
        self._connected_once.discard(kernel_id)
        self._disconnected_at.pop(kernel_id, None)
        self._pages.pop(kernel_id, None)


def requested_kernel(url: str) -> str | None:
    """The kernel id a page asks for back (:data:`KERNEL_PARAMETER` in its address), or None."""
    values = parse_qs(urlsplit(url).query).get(KERNEL_PARAMETER, [])
    return values[0] if len(values) == 1 and values[0] else None
