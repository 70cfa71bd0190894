"""A dashboard server in a subprocess and a headless tab that talks viser's websocket protocol.

No browser needed: :class:`HeadlessTab` connects like a browser tab (the server builds the
whole per-tab dashboard for it), reads the messages the server sends (GUI elements, plots,
the status line) and can set a control's value as the page would.
"""

from __future__ import annotations

import contextlib
import os
import re
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import msgspec
import psutil
import viser
import zstandard
from viser import _messages
from websockets.sync.client import ClientConnection, connect

from tests.waiting import wait_until

REPO = Path(__file__).resolve().parents[1]
_UPDATE_RE = re.compile(r"\(update (\d+)\)")


class PeakRss:
    """The peak RSS [B] of process ``pid`` with all its children, sampled every ``interval_s``
    in a thread while the ``with`` block runs (:attr:`peak_bytes`)."""

    def __init__(self, pid: int, interval_s: float = 0.2) -> None:
        self._proc = psutil.Process(pid)
        self._interval_s = interval_s
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._sample, daemon=True)
        self.peak_bytes = 0

    def _sample(self) -> None:
        while not self._stop.is_set():
            try:
                rss = self._proc.memory_info().rss + sum(
                    c.memory_info().rss for c in self._proc.children(recursive=True)
                )
            except psutil.Error:
                rss = 0
            self.peak_bytes = max(self.peak_bytes, rss)
            self._stop.wait(self._interval_s)

    def __enter__(self) -> PeakRss:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join(5)


def free_port() -> int:
    """A TCP port that was free a moment ago."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class ServerProcess:
    """``python -m app.cli serve --port P`` with stdout/stderr captured to ``log_path``.

    Parameters
    ----------
    log_path : Path
        File receiving the server's output.
    port : int, optional
        Default: a free port.
    timeout_s : float, optional
        How long to wait for the server to be ready; default 180 s, or 300 s with
        ``wait_paper``. Ready means the simulation kernel is loaded: on a cold numba cache
        (a clean clone, a test run alone) the server compiles it first, 45 s of CPU here and
        over a minute on a slow CI machine; ``./scripts/test`` fills the cache beforehand.
    wait_paper : bool
        Also wait until the paper's figures (the "Paper" tab) are computed, so that this
        background work does not overlap a measurement.
    """

    def __init__(
        self,
        log_path: Path,
        port: int | None = None,
        timeout_s: float | None = None,
        wait_paper: bool = False,
    ) -> None:
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.log_path = Path(log_path)
        self._log = open(self.log_path, "w")  # noqa: SIM115 - closed in stop()
        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "app.cli", "serve", "--port", str(self.port)],
            cwd=REPO,
            stdout=self._log,
            stderr=subprocess.STDOUT,
            env=env,
        )
        if timeout_s is None:
            timeout_s = 300.0 if wait_paper else 180.0

        def ready() -> bool:
            if self.proc.poll() is not None:
                raise RuntimeError(f"server exited early:\n{self.log_text()}")
            text = self.log_text()
            up = "dashboard: http" in text and "simulation kernel ready" in text
            return up and (not wait_paper or "paper figures ready" in text)

        try:
            wait_until(ready, timeout_s, "the server's start", interval_s=0.1)
        except AssertionError:
            self.stop()
            raise RuntimeError(
                f"server did not start within {timeout_s} s:\n{self.log_text()}"
            ) from None

    @property
    def pid(self) -> int:
        """Process id of the server."""
        return self.proc.pid

    def log_text(self) -> str:
        """Everything the server printed so far."""
        return self.log_path.read_text(errors="replace")

    def stop(self) -> None:
        """Stop the server (SIGINT first, like Ctrl-C)."""
        if self.proc.poll() is None:
            self.proc.send_signal(2)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        self._log.close()


def _encode(message: Any) -> bytes:
    return msgspec.msgpack.encode(message.as_serializable_dict())


def _camera_message() -> bytes:
    return _encode(
        _messages.ViewerCameraMessage(
            wxyz=(1.0, 0.0, 0.0, 0.0),
            position=(1.3, -2.7, 1.25),
            fov=1.0,
            near=0.01,
            far=100.0,
            image_height=600,
            image_width=800,
            look_at=(0.0, 0.0, 0.6),
            up_direction=(0.0, 0.0, 1.0),
        )
    )


class HeadlessTab:
    """A dashboard tab without a browser: viser's websocket, decoded messages, no rendering.

    Parameters
    ----------
    url : str
        ``http://host:port`` of the dashboard.
    """

    def __init__(self, url: str) -> None:
        self._ws: ClientConnection = connect(
            url.replace("http://", "ws://"),
            subprotocols=[f"viser-v{viser.__version__}"],  # type: ignore[list-item]
            max_size=None,
            open_timeout=10,
        )
        self._ws.send(_camera_message())
        self.elements: dict[str, dict[str, Any]] = {}  # uuid → creation message
        self.status = ""
        self.figures: dict[str, dict[str, Any]] = {}  # plot kind → last figure

    def close(self) -> None:
        """Disconnect (the server then closes the tab's session)."""
        self._ws.close()

    def __enter__(self) -> HeadlessTab:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _receive(self, timeout_s: float) -> None:
        frame = self._ws.recv(timeout=max(timeout_s, 0.01))
        if not isinstance(frame, bytes):
            return
        size = int.from_bytes(frame[8:16], "little")
        batch = msgspec.msgpack.decode(
            zstandard.ZstdDecompressor().decompress(frame[16 : 16 + size])
        )
        for message in batch.get("messages", []):
            self._read(message)

    def _read(self, message: dict[str, Any]) -> None:
        kind = message.get("type", "")
        uuid = message.get("uuid")
        if kind.startswith("Gui") and kind.endswith("Message") and "props" in message:
            self.elements[uuid] = message
            self._props(uuid, message["props"])
        elif kind == "GuiUpdateMessage" and uuid in self.elements:
            self.elements[uuid]["props"].update(message["updates"])
            self._props(uuid, message["updates"])

    def _props(self, uuid: str, props: dict[str, Any]) -> None:
        content = props.get("_markdown")
        if isinstance(content, str) and _UPDATE_RE.search(content):
            self.status = content
        figure = props.get("_plotly_json_str")
        if isinstance(figure, str) and figure:  # "" is viser's empty plot (a new element)
            fig = msgspec.json.decode(figure)
            kind = (fig.get("layout", {}).get("meta") or {}).get("kind")
            if kind:
                self.figures[kind] = fig

    def uuid_of(self, label: str) -> str:
        """The uuid of the control labelled ``label``."""
        for uuid, message in self.elements.items():
            if message["props"].get("label") == label:
                return uuid
        raise KeyError(label)

    def set_value(self, label: str, value: Any) -> None:
        """Set the control ``label`` as the page would when the user changes it."""
        self._ws.send(_encode(_messages.GuiUpdateMessage(self.uuid_of(label), {"value": value})))

    def click(self, label: str) -> None:
        """Click the button ``label`` as the page would."""
        self.set_value(label, True)

    def wait_until(self, ready: Callable[[HeadlessTab], bool], timeout_s: float = 30.0) -> None:
        """Receive until ``ready(self)`` is true."""
        deadline = time.monotonic() + timeout_s
        while not ready(self):
            if time.monotonic() >= deadline:
                raise TimeoutError(f"not ready within {timeout_s} s: {self.status!r}")
            with contextlib.suppress(TimeoutError):
                self._receive(deadline - time.monotonic())

    def keep_reading(self) -> None:
        """From now on read (and drop) everything the server sends, in a thread, as a browser
        would, until the connection closes; then the tab's other methods are not to be used.

        A tab that stops reading fills its websocket's queue: the server's closing handshake
        then waits for it (viser's stop gives up after ~6 s).
        """

        def drain() -> None:
            with contextlib.suppress(Exception):
                while True:
                    self._ws.recv()

        threading.Thread(target=drain, name="headless-tab-drain", daemon=True).start()

    def update_number(self) -> int:
        """Generation shown in the status line (0 before the first)."""
        m = _UPDATE_RE.search(self.status)
        return int(m.group(1)) if m else 0

    def wait_status(self, pattern: str, after: int = 0, timeout_s: float = 30.0) -> str:
        """Receive until the status line matches ``pattern`` for an update newer than ``after``."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if re.search(pattern, self.status) and self.update_number() > after:
                return self.status
            try:
                self._receive(deadline - time.monotonic())
            except TimeoutError:
                break
        raise TimeoutError(f"status never matched {pattern!r} after #{after}: {self.status!r}")


def headless_tab(url: str, timeout_s: float = 30.0) -> float:
    """Connect a headless tab, wait until the dashboard reports "up to date", disconnect.

    Returns the seconds it took. The server builds the whole per-tab dashboard and runs one
    full recompute for it, exactly as for a real tab, so connect/disconnect cycles exercise
    creation and release of the session's state and threads.
    """
    t0 = time.monotonic()
    with HeadlessTab(url) as tab:
        tab.wait_status("up to date", timeout_s=timeout_s)
    return time.monotonic() - t0
