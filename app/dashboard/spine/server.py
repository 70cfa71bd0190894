"""The viser dashboard server: ``emd-lab serve`` (see :func:`serve`).

Each browser tab gets its own :class:`app.dashboard.spine.session.ClientSession` (GUI, scene,
results, a recompute worker and an animation thread), made in ``on_client_connect`` and closed
in ``on_client_disconnect``. Nothing per-tab lives in ``server.gui`` / ``server.scene``. The
one shared thing is :class:`app.paper.data.PaperData`: the paper's figures and claims,
computed once in a background thread at start and then read-only.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import errno
import logging
import signal
import socket
import sys
import threading
import time

import viser

from app.dashboard.compute.laws import paper_laws
from app.dashboard.spine import viser_fixes
from app.dashboard.spine.session import ClientSession
from app.explore.engine import close_all_engines
from app.paper.data import PaperData
from model.quoted_facts import ModelFacts, model_facts
from model.timedomain.laws.registry import CONTROLLER_NAMES
from model.timedomain.simulate import warm_up

__all__ = [
    "DashboardServer",
    "PortInUseError",
    "serve",
    "shut_down",
    "check_port_free",
    "tune_malloc",
    "release_memory",
]

log = logging.getLogger("emd_lab.dashboard")

ENGINE_CLOSE_TIMEOUT_S = 6.0
"""How long a stopping server waits for the study clusters to close [s] (~1 s each)."""


_M_MMAP_THRESHOLD = -3  # glibc mallopt parameter


def _libc() -> ctypes.CDLL | None:
    name = ctypes.util.find_library("c")
    try:
        libc = ctypes.CDLL(name or "libc.so.6")
        libc.mallopt  # noqa: B018 - glibc only
        libc.malloc_trim  # noqa: B018
    except (OSError, AttributeError):
        return None
    return libc


_LIBC = _libc()


def tune_malloc() -> None:
    """Keep glibc from hoarding freed simulation buffers (no-op elsewhere).

    Every tab has its own worker thread, so its own malloc arena; with glibc's *dynamic* mmap
    threshold the multi-megabyte arrays of a simulation end up inside those arenas and stay
    resident after the tab is gone (~7 MB per connect/disconnect cycle measured). A fixed
    threshold of 256 KiB makes large arrays mmap-backed, returned to the OS when freed.
    """
    if _LIBC is not None:
        _LIBC.mallopt(_M_MMAP_THRESHOLD, 256 * 1024)


def release_memory() -> None:
    """Return free heap memory to the OS (glibc ``malloc_trim``; no-op elsewhere)."""
    if _LIBC is not None:
        _LIBC.malloc_trim(0)


class PortInUseError(OSError):
    """The requested TCP port is taken (viser would silently move to another one)."""


def check_port_free(host: str, port: int) -> None:
    """Raise :class:`PortInUseError` if ``host:port`` cannot be bound.

    Raises
    ------
    PortInUseError
        With a message naming the port and how to choose another one.
    ValueError
        For a port outside 1–65535.
    """
    if not 0 < port < 65536:
        raise ValueError(f"port {port} is out of range: allowed 1–65535")
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as sock:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as asyncio's server does
        try:
            sock.bind((host, port))
        except OSError as exc:
            if exc.errno == errno.EADDRINUSE:
                raise PortInUseError(
                    exc.errno,
                    f"port {port} on {host} is already in use; stop the other program or "
                    f"choose another port with --port",
                ) from None
            raise


class DashboardServer:
    """A running dashboard: the viser server plus one session per connected tab.

    Parameters
    ----------
    host : str
        Interface to listen on (``127.0.0.1`` by default; ``0.0.0.0`` for all).
    port : int
        TCP port; a taken port raises :class:`PortInUseError`.
    warm_up : bool
        Compile / load the simulation kernel in a background thread at start.
    paper : bool
        Compute the paper's figures and claims (the "Paper" tab) once, in a background thread
        started after the warm-up; shared read-only by every tab.
    """

    def __init__(
        self, host: str = "127.0.0.1", port: int = 8080, warm_up: bool = True, paper: bool = True
    ) -> None:
        check_port_free(host, port)
        tune_malloc()
        self.sessions: dict[int, ClientSession] = {}
        self._lock = threading.Lock()
        self._gone: set[int] = set()
        self.warm = threading.Event()
        self.facts_ready = threading.Event()
        if warm_up:
            threading.Thread(target=self._warm_up, name="warm-up", daemon=True).start()
        else:
            self.warm.set()
            self.facts_ready.set()
        self.paper: PaperData | None = PaperData(after=self.warm) if paper else None
        if self.paper is not None:
            self.paper.start()
        viser_fixes.install()
        self.server = viser.ViserServer(host=host, port=port, label="EMD Suspension Lab",
                                        verbose=False)  # fmt: skip
        if self.server.get_port() != port:  # lost a race for the port: never move silently
            self.server.stop()
            raise PortInUseError(errno.EADDRINUSE, f"port {port} on {host} is already in use")
        self.host = host
        self.port = port
        self.server.gui.set_panel_label("EMD Suspension Lab")
        self.server.initial_camera.position = (1.05, -2.2, 1.1)
        self.server.initial_camera.look_at = (0.0, 0.0, 0.6)
        self.server.on_client_connect(self._on_connect)
        self.server.on_client_disconnect(self._on_disconnect)

    def _warm_up(self) -> None:
        """The loops of the laws every page simulates (the paper's three,
        :func:`app.dashboard.compute.laws.time_laws`) first: ``warm`` is set once they are
        there, the model's facts follow, then every other law's loop (each law has a loop of
        its own, ~30 s of compiling each on a clean clone, which a page that picks another law
        meanwhile pays on that law's first run)."""
        first = paper_laws()
        t0 = time.perf_counter()
        try:
            warm_up(first)
        finally:
            self.warm.set()
        log.info("simulation kernel ready in %.1f s", time.perf_counter() - t0)
        try:
            model_facts()
        except Exception:  # a bug: the text then says the numbers are missing
            log.exception("computing the model's facts for the About tab failed")
        else:
            self.facts_ready.set()
            log.info("model facts ready")
        try:
            warm_up(tuple(n for n in CONTROLLER_NAMES if n not in first))
        except Exception:  # the law's first run reports it in its tab
            log.exception("loading the other laws' simulation loops failed")
        else:
            log.info("every law's simulation loop ready in %.1f s", time.perf_counter() - t0)

    def facts(self) -> ModelFacts | None:
        """The model's numbers the dashboard's text quotes, or None until computed."""
        return model_facts() if self.facts_ready.is_set() else None

    @property
    def url(self) -> str:
        """Address to open in a browser."""
        shown = "localhost" if self.host in ("0.0.0.0", "::", "") else self.host
        if ":" in shown:
            shown = f"[{shown}]"
        return f"http://{shown}:{self.port}"

    def _on_connect(self, client: viser.ClientHandle) -> None:
        session = ClientSession(client, paper=self.paper, facts=self.facts)
        with self._lock:
            gone = client.client_id in self._gone
            self._gone.discard(client.client_id)
            if not gone:
                self.sessions[client.client_id] = session
        if gone:  # the tab closed while its dashboard was being built
            session.close()
        else:
            log.info("tab %d connected (%d open)", client.client_id, len(self.sessions))

    def _on_disconnect(self, client: viser.ClientHandle) -> None:
        with self._lock:
            session = self.sessions.pop(client.client_id, None)
            if session is None:
                self._gone.add(client.client_id)
        if session is not None:
            session.close()
            release_memory()
            tab_threads = sum(
                t.name.startswith(("recompute-", "animate-")) for t in threading.enumerate()
            )
            log.info(
                "tab %d closed (%d open, %d tab threads alive)",
                client.client_id,
                len(self.sessions),
                tab_threads,
            )

    def close_sessions(self) -> None:
        """Close every tab's session (their studies cancelled, their clusters closing)."""
        with self._lock:
            sessions = list(self.sessions.values())
            self.sessions.clear()
        for session in sessions:
            session.close()

    def stop(self) -> None:
        """Close every session and stop the server."""
        self.close_sessions()
        self.server.stop()


def shut_down(dashboard: DashboardServer) -> None:
    """Stop ``dashboard`` and close every study cluster of this process (the end of
    ``emd-lab serve``), within about :data:`ENGINE_CLOSE_TIMEOUT_S`.

    The clusters (the Explore tab's, started on a first study and closed with its tab) are
    closed here, before the interpreter exits, also one still starting or still closing for a
    tab that closed a moment ago (:func:`app.explore.engine.close_all_engines`, which also
    refuses new ones), while viser stops (which waits up to ~6 s for its connections).
    Left to the interpreter's exit, distributed's ``atexit`` hook closes them on a stopping
    event loop: a traceback (``UnboundLocalError`` in ``close_clusters``), and worker
    processes may be left behind.
    """
    dashboard.close_sessions()
    left: list[object] = []
    closer = threading.Thread(
        target=lambda: left.extend(close_all_engines(timeout_s=ENGINE_CLOSE_TIMEOUT_S)),
        name="close-clusters",
        daemon=True,
    )
    closer.start()
    dashboard.server.stop()
    closer.join(ENGINE_CLOSE_TIMEOUT_S + 1.0)
    if left or closer.is_alive():
        log.warning("study clusters did not close in time")


def serve(host: str = "127.0.0.1", port: int = 8080) -> int:
    """Run the dashboard until Ctrl-C; returns the exit status (``emd-lab serve``).

    Prints the URL on start. A taken port is an error (exit status 2), never a silent move to
    another port.
    """
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s")
    try:
        dashboard = DashboardServer(host=host, port=port)
    except (PortInUseError, ValueError) as exc:
        print(f"emd-lab serve: error: {exc.strerror if isinstance(exc, OSError) else exc}",
              file=sys.stderr)  # fmt: skip
        return 2
    except OSError as exc:
        print(f"emd-lab serve: error: cannot listen on {host}:{port}: {exc}", file=sys.stderr)
        return 2

    def _terminate(_signum: int, _frame: object) -> None:
        raise KeyboardInterrupt  # `docker stop` sends SIGTERM: shut down like Ctrl-C

    signal.signal(signal.SIGTERM, _terminate)
    where = " (all interfaces)" if host in ("0.0.0.0", "::") else ""
    print(f"EMD Suspension Lab dashboard: {dashboard.url}{where} — Ctrl-C to stop", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
    finally:
        shut_down(dashboard)
    return 0
