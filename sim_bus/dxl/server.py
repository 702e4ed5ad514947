"""Serve chains to another process in real time: one pty or TCP endpoint per chain.

:class:`BusServer` owns the endpoints (:mod:`sim_bus.dxl.endpoints`) and one loop (a thread
with :meth:`BusServer.start`, or the caller's thread with :meth:`BusServer.run`, which stops
cleanly on SIGINT/SIGTERM). Each turn of the loop:

1. advances every chain's motor/joint models to the wall clock (``time.monotonic_ns``) in
   steps of ``model_step_s`` (1 ms); a stall longer than ``max_catchup_s`` is skipped, not
   replayed, and counted in ``skipped_steps``;
2. executes the bytes that arrived (the models are brought up to date first) and queues the
   replies, released at once, or with ``wire_delay`` when the simulated wire would have
   delivered them (Return Delay Times, bytes at the chain's baud rate, injected delays);
3. drops a partial packet after ``inter_byte_timeout_s`` of silence (1.5 ms, dynamixel.md 1.1);
4. waits in ``select`` for bytes, for the next release, at most ``poll_s``.

Other threads that touch a served chain (tests injecting faults) hold :attr:`BusServer.lock`.
"""

from __future__ import annotations

import contextlib
import os
import select
import signal
import threading
import time
from collections import deque
from collections.abc import Sequence
from typing import Literal

from sim_bus.dxl.chain import Chain
from sim_bus.dxl.endpoints import Endpoint, PtyEndpoint, TcpEndpoint
from sim_bus.dxl.errors import ServerError
from sim_bus.dxl.wire import BITS_PER_BYTE, Transaction


def release_offsets(
    transactions: Sequence[Transaction], baud_bps: int, wire_delay: bool
) -> list[tuple[float, bytes]]:
    """``(release time [s] after the last request byte arrived, reply bytes)`` per reply.

    Without ``wire_delay`` everything is released at once (offset 0). With it, each reply
    comes when the simulated wire would have finished delivering it; a second instruction in
    the same burst starts when the first transaction ended.
    """
    out = []
    base = 0.0
    for tx in transactions:
        request_s = tx.request_bytes * BITS_PER_BYTE / baud_bps
        for reply in tx.replies:
            out.append((base + reply.end_s - request_s if wire_delay else 0.0, reply.data))
        if wire_delay:
            base += tx.duration_s - request_s
    return out


class BusServer:
    """Endpoints for ``chains`` and the real-time loop (see the module docstring).

    ``kind`` "pty" or "tcp"; with "tcp" chain *k* listens on ``tcp_port + k`` (``tcp_port``
    0: any free ports). ``addresses`` lists where to connect, one per chain.
    """

    def __init__(
        self,
        chains: Sequence[Chain],
        *,
        kind: Literal["pty", "tcp"] = "pty",
        tcp_port: int = 0,
        model_step_s: float = 1e-3,
        wire_delay: bool = False,
        poll_s: float = 2e-3,
        max_catchup_s: float = 0.1,
        inter_byte_timeout_s: float = 1.5e-3,
    ) -> None:
        if not chains:
            raise ServerError("nothing to serve: no chains")
        if kind not in ("pty", "tcp"):
            raise ServerError(f"endpoint kind {kind!r} is not 'pty' or 'tcp'")
        self.chains = list(chains)
        self.endpoints: list[Endpoint] = []
        try:
            for k in range(len(self.chains)):
                port = tcp_port + k if tcp_port else 0
                self.endpoints.append(PtyEndpoint() if kind == "pty" else TcpEndpoint(port))
        except ServerError:
            self._close_endpoints()
            raise
        self.model_step_ns = round(model_step_s * 1e9)
        self.wire_delay = wire_delay
        self.poll_s = poll_s
        self.max_catchup_steps = max(1, round(max_catchup_s / model_step_s))
        self.inter_byte_timeout_ns = round(inter_byte_timeout_s * 1e9)
        self.lock = threading.RLock()
        self.model_steps = 0
        self.skipped_steps = 0
        self._release: list[deque[tuple[int, bytes]]] = [deque() for _ in self.chains]
        self._last_rx_ns = [0] * len(self.chains)
        self._t0_ns = time.monotonic_ns()
        self._stop = threading.Event()
        self._wake_read, self._wake_write = os.pipe()
        self._thread: threading.Thread | None = None
        self._closed = False

    @property
    def addresses(self) -> list[str]:
        """Where to connect, one per chain: a pty path or a ``socket://`` URL."""
        return [e.address for e in self.endpoints]

    @property
    def running(self) -> bool:
        """Whether the serving thread is alive."""
        return self._thread is not None and self._thread.is_alive()

    # --- lifecycle ----------------------------------------------------------------------
    def start(self) -> BusServer:
        """Serve in a daemon thread until :meth:`stop`."""
        if self._thread is not None:
            raise ServerError("server already started")
        self._thread = threading.Thread(target=self.serve, name="dxl bus server", daemon=True)
        self._thread.start()
        return self

    def stop(self, timeout_s: float = 5.0) -> None:
        """Stop the loop (bounded wait) and close every endpoint."""
        self._stop.set()
        with contextlib.suppress(OSError):
            os.write(self._wake_write, b"x")
        if self._thread is not None:
            self._thread.join(timeout_s)
            if self._thread.is_alive():
                raise ServerError(f"bus server thread did not stop within {timeout_s} s")
        self.close()

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._close_endpoints()
        for fd in (self._wake_read, self._wake_write):
            with contextlib.suppress(OSError):
                os.close(fd)

    def _close_endpoints(self) -> None:
        for endpoint in self.endpoints:
            endpoint.close()

    def __enter__(self) -> BusServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def run(self, duration_s: float | None = None) -> None:
        """Serve in this (main) thread until SIGINT/SIGTERM or ``duration_s`` [s]; then close."""

        def on_signal(signum: int, frame: object) -> None:
            self._stop.set()
            with contextlib.suppress(OSError):
                os.write(self._wake_write, b"x")

        previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            self.serve(duration_s)
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)
            self.close()

    # --- the loop -----------------------------------------------------------------------
    def serve(self, duration_s: float | None = None) -> None:
        """The loop (see the module docstring); returns when stopped or after ``duration_s``."""
        start = time.monotonic_ns()
        end = None if duration_s is None else start + round(duration_s * 1e9)
        self._t0_ns = start
        while not self._stop.is_set():
            now = time.monotonic_ns()
            if end is not None and now >= end:
                return
            self._advance(now)
            self._release_due(now)
            self._idle_flush(now)
            readers, writers = self._fds()
            ready_r, ready_w, _ = select.select(readers, writers, [], self._timeout_s(now))
            for fd in ready_r:
                self._on_readable(fd)
            for endpoint in self.endpoints:
                if endpoint.write_fd() in ready_w:
                    endpoint.flush()

    def _fds(self) -> tuple[list[int], list[int]]:
        readers = [self._wake_read]
        writers = []
        for endpoint in self.endpoints:
            readers += endpoint.read_fds()
            fd = endpoint.write_fd()
            if fd is not None:
                writers.append(fd)
        return readers, writers

    def _timeout_s(self, now: int) -> float:
        timeout = self.poll_s
        for queue in self._release:
            if queue:
                timeout = min(timeout, max(0.0, (queue[0][0] - now) * 1e-9))
        return timeout

    def _advance(self, now: int) -> None:
        due = (now - self._t0_ns) // self.model_step_ns - self.model_steps - self.skipped_steps
        if due <= 0:
            return
        if due > self.max_catchup_steps:
            self.skipped_steps += due - self.max_catchup_steps
            due = self.max_catchup_steps
        with self.lock:
            for chain in self.chains:
                chain.advance(due * self.model_step_ns * 1e-9)
        self.model_steps += due

    def _on_readable(self, fd: int) -> None:
        if fd == self._wake_read:
            with contextlib.suppress(OSError):
                os.read(self._wake_read, 64)
            return
        for k, endpoint in enumerate(self.endpoints):
            if fd in endpoint.read_fds():
                data = endpoint.on_readable(fd)
                if data:
                    self._execute(k, data)
                if isinstance(endpoint, TcpEndpoint) and endpoint.disconnected:
                    endpoint.disconnected = False
                    with self.lock:
                        self.chains[k].flush()  # a half-sent packet dies with its client

    def _execute(self, k: int, data: bytes) -> None:
        now = time.monotonic_ns()
        self._advance(now)
        self._last_rx_ns[k] = now
        chain, queue = self.chains[k], self._release[k]
        with self.lock:
            transactions = chain.process(data)
        base = max(queue[-1][0] if queue else now, now)
        for offset_s, reply in release_offsets(transactions, chain.baud_bps, self.wire_delay):
            queue.append((base + round(offset_s * 1e9), reply))
        self._release_due(now)

    def _release_due(self, now: int) -> None:
        for endpoint, queue in zip(self.endpoints, self._release, strict=True):
            while queue and queue[0][0] <= now:
                endpoint.send(queue.popleft()[1])

    def _idle_flush(self, now: int) -> None:
        for k, chain in enumerate(self.chains):
            if chain.parser.buffered and now - self._last_rx_ns[k] > self.inter_byte_timeout_ns:
                with self.lock:
                    chain.flush()
