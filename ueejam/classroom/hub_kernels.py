"""A student's own pre-run explorer kernel in their single-user server on a hub.

Voila 0.5 pre-runs ("preheats") kernels only in its standalone app: its jupyter_server extension,
which a hub's single-user server runs, starts a kernel and runs the notebook when the page is asked
for. A class arriving on a hub so paid, per student and on the class's cores, for a Python start, the
explorer's imports and the notebook's first run while every page waited (``python -m benchmarks
classroom --server both`` measures the two servers with the same class). Here the single-user server does
what the class server does (:mod:`ueejam.classroom.voila_kernels`), for one student:

- :class:`HubKernelManager` (``ServerApp.kernel_manager_class``) is Voila's pooling manager on
  :class:`~ueejam.classroom.voila_kernels.ClassKernelManager`, fed with what the server extension
  has rather than the standalone app's attributes; its pool holds :data:`POOL_SIZE` kernel of the
  app, and once the student has taken it, no spare (a second tab starts a kernel of its own, as
  before). A reload gets the student's own kernel back, page and widgets included (the template's
  ``?ueejam-kernel=``), instead of a new kernel;
- this module is also a jupyter_server extension: once the server's event loop runs it fills the
  pool (:func:`_start_jupyter_server_extension`), so a server the lecturer pre-starts
  (:func:`ueejam.classroom.hub.prestart`) has the explorer run before its student arrives; and it
  answers ``GET <base_url>ueejam/pool`` (:class:`PoolHandler`) with whether the pool is warm, which
  the pre-start waits for.
"""

from __future__ import annotations

import json
import os

from jupyter_server.base.handlers import APIHandler
from jupyter_server.utils import url_path_join
from tornado import web
from voila.configuration import VoilaConfiguration
from voila.notebook_renderer import NotebookRenderer
from voila.paths import collect_template_paths
from voila.utils import get_page_config
from voila.voila_kernel_manager import voila_kernel_manager_factory

from .voila_kernels import ClassKernelManager

#: Pre-run kernels of the app in a student's server, before the student arrives.
POOL_SIZE = 1
#: The app's notebook in the student's home (``ueejam.classroom.hub.APP_NAME``, not imported: a cycle).
APP_NAME = "explorer-app.ipynb"
#: The address (under the server's base URL) of :class:`PoolHandler`.
POOL_PATH = "ueejam/pool"

_VoilaPooled = voila_kernel_manager_factory(ClassKernelManager, preheat_kernel=True, default_pool_size=POOL_SIZE)


class HubKernelManager(_VoilaPooled):
    """Voila's pooling kernel manager (one pre-run kernel of the app) inside a single-user server."""

    def __init__(self, **kwargs):
        # not Voila's own __init__: it reads the standalone app's notebook_path and fills at once, before the
        # server's loop and web app exist; the pool is filled by _start_jupyter_server_extension
        ClassKernelManager.__init__(self, **kwargs)
        self._wait_at_startup = True
        self.notebook_data = {}
        self._pools = {}
        self.root_dir = self.parent.root_dir
        self.notebook_path = None
        self._voila_configuration: VoilaConfiguration | None = None

    def attach(self, server_app) -> None:
        """What the pool's renders need from the server (its Voila settings, template, web app)."""
        self._voila_configuration = VoilaConfiguration(parent=server_app)
        # Voila's pool reads the standalone app's server_url: on a single-user server, its base URL
        if not hasattr(server_app, "server_url"):
            server_app.server_url = server_app.base_url

    def fill(self) -> None:
        """Start the pool's kernel(s) of the app now (each runs the notebook)."""
        if os.path.isfile(os.path.join(self.root_dir, APP_NAME)):
            self.fill_if_needed(delay=0, notebook_name=APP_NAME)

    def get_pool_size(self, notebook_name: str) -> int:
        """At least 1 once the app has been rendered: Voila's handler asks the pool (and so this manager's
        :meth:`get_rendered_notebook`, which hands a reload its kernel back) only while it reports a kernel,
        and here the pool is empty once the student has taken theirs."""
        size = super().get_pool_size(notebook_name)
        return max(size, 1) if notebook_name in self.notebook_data else size

    def pool_state(self) -> dict:
        """Kernels of the app ready in the pool, and starting."""
        pool = self._pools.get(APP_NAME, [])
        ready = sum(1 for t in pool if t.done() and not t.cancelled() and t.exception() is None)
        return dict(ready=ready, starting=sum(1 for t in pool if not t.done()), taken=len(self._connected_once))

    def _notebook_renderer_factory(self, notebook_path: str | None = None) -> NotebookRenderer:
        """Voila's renderer of a pool kernel's page, from the single-user server's settings."""
        server = self.parent
        voila_configuration = self._voila_configuration or VoilaConfiguration(parent=server)
        settings = server.web_app.settings
        page_config = get_page_config(
            base_url=server.base_url, settings=settings, log=server.log, voila_configuration=voila_configuration
        )
        return NotebookRenderer(
            voila_configuration=voila_configuration,
            traitlet_config=server.config,
            notebook_path=notebook_path,
            template_paths=collect_template_paths(["voila", "nbconvert"], voila_configuration.template),
            config_manager=server.config_manager,
            contents_manager=server.contents_manager,
            base_url=server.base_url,
            kernel_spec_manager=server.kernel_spec_manager,
            page_config=page_config,
            mathjax_config=settings.get("mathjax_config"),
            mathjax_url=settings.get("mathjax_url"),
        )


class PoolHandler(APIHandler):
    """``GET``: the student's pool, as JSON (``ready``, ``starting``, ``taken``); 404 without a pool."""

    @web.authenticated
    def get(self):
        manager = self.kernel_manager
        if not isinstance(manager, HubKernelManager):
            raise web.HTTPError(404, "no pre-run kernels in this server")
        self.finish(json.dumps(manager.pool_state()))


def _jupyter_server_extension_points():
    return [{"module": "ueejam.classroom.hub_kernels"}]


def _load_jupyter_server_extension(server_app) -> None:
    if isinstance(server_app.kernel_manager, HubKernelManager):
        server_app.kernel_manager.attach(server_app)
    base = server_app.web_app.settings["base_url"]
    server_app.web_app.add_handlers(".*$", [(url_path_join(base, POOL_PATH), PoolHandler)])


async def _start_jupyter_server_extension(server_app) -> None:
    if isinstance(server_app.kernel_manager, HubKernelManager):
        server_app.kernel_manager.fill()
