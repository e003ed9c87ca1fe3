"""The hub's proxy: the Python configurable-http-proxy, passing a websocket's subprotocol back.

The Python proxy (``configurable-http-proxy`` on PyPI, 0.4.0) connects to the student's server
with the browser's headers, the server accepts JupyterLab's kernel protocol
(``Sec-WebSocket-Protocol: v1.kernel.websocket.jupyter.org``), but the proxy answers the browser
without that header, so Chromium drops the connection ("Sent non-empty 'Sec-WebSocket-Protocol'
header but no response was received": a console error on every page) and the page connects
again. Here the proxy answers with the protocol the server chose; and it forwards the browser's
binary frames (that protocol's) as binary frames, where 0.4.0 sent them on as text frames, which the
server refused by closing the connection. Its HTTP client forwards up to :data:`MAX_CLIENTS` requests
at once, not 10. deploy/jupyterhub_config.py
runs this file as the hub's proxy command; its arguments are the proxy's.
"""

from configurable_http_proxy.cli import main
from configurable_http_proxy.handlers import ProxyHandler
from tornado.httpclient import AsyncHTTPClient

#: Requests the proxy forwards at once: tornado's client has 10 by default and queues the rest, so a
#: class arriving together (a page's scripts and styles, and each spawn's progress stream, held open
#: until the server is up) waited behind each other until they timed out.
MAX_CLIENTS = 1000


def select_subprotocol(self, subprotocols):
    """The subprotocol the student's server chose (the proxy's connection to it is open by now), if offered."""
    client = getattr(self, "ws_client", None)
    chosen = client.selected_subprotocol if client is not None else None
    return chosen if chosen in subprotocols else None


def on_message(self, message):
    """The browser's frame to the student's server, binary as binary (0.4.0's, with its ``binary`` flag)."""
    if self.ws_client:
        prefix = self.target["prefix"] if self.target else ""
        if prefix:
            self.proxy.update_last_activity(prefix)  # the culler's record of the server's traffic
        self.ws_client.write_message(message, binary=isinstance(message, bytes))


ProxyHandler.select_subprotocol = select_subprotocol
ProxyHandler.on_message = on_message
AsyncHTTPClient.configure(None, max_clients=MAX_CLIENTS)

if __name__ == "__main__":
    main()
