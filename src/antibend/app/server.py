"""Serving the explorer page: one Bokeh server on this machine, every resource served by it.

The page loads nothing from outside the server: Bokeh's and Panel's scripts and style
sheets are served by the server itself from the installed packages (``/static/``), any
extension resource is inlined rather than fetched from a CDN (``pn.config.inline``), no
template or web font is used, and the server listens on the loopback address only unless
told otherwise.  The browser test records every request of the page and checks its host.
"""

from __future__ import annotations

import socket
from concurrent.futures import ThreadPoolExecutor

import panel as pn

from .design import Design
from .page import ExplorePage

__all__ = ["WORKERS", "check_port", "make_server", "page_factory"]

#: Worker threads shared by the sessions: the FRF panel never waits for the slower comfort panel.
WORKERS = 3


def page_factory(base: Design, executor):
    """The function the server calls for each new browser session (restores a design from its URL).

    Parameters
    ----------
    base : Design
        The design the server was started with.
    executor : concurrent.futures.Executor
        Worker threads shared by the sessions.
    """

    def page():
        pn.config.inline = True
        query = dict(pn.state.session_args) if pn.state.session_args else {}
        return ExplorePage(base, executor, query).view()

    return page


def check_port(address: str, port: int) -> None:
    """Raise OSError if ``address:port`` cannot be listened on (before the server binds it).

    Parameters
    ----------
    address : str
        Host address to bind.
    port : int
        TCP port.

    Raises
    ------
    OSError
        If the address and port cannot be bound.
    """
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        probe.bind((address, port))


def make_server(base: Design, *, port: int = 5006, address: str = "127.0.0.1", show: bool = False):
    """A Bokeh server for the page of ``base`` on ``address:port`` (not started).

    Parameters
    ----------
    base : Design
        The design a page without a URL query shows.
    port : int
        TCP port (0: any free one).
    address : str
        Interface to listen on (default the loopback one: the page is local).
    show : bool
        Open the page in the default browser once the server runs.

    Raises
    ------
    OSError
        The port cannot be listened on (in use, or not allowed).

    Returns
    -------
    bokeh.server.server.Server
        ``.start()``/``io_loop.start()`` serve it; ``.port`` is the port it listens on.
    """
    check_port(address, port)
    pn.config.inline = True
    executor = ThreadPoolExecutor(WORKERS, thread_name_prefix="antibend-explore")
    origins = [f"{address}:{port}", f"localhost:{port}"] if port else None
    server = pn.serve(
        {"/": page_factory(base, executor)},
        port=port,
        address=address,
        websocket_origin=origins,
        show=show,
        start=False,
        title="antibend explore",
        verbose=False,
    )
    return server
