"""The whole robot served in real time: one pty or TCP port per motor chain, sensors on SLCAN.

:class:`RobotServer` owns a :class:`RobotSim` whose sensor nodes send on an
:class:`sim_bus.sensors.SlcanPtyServer` (``can_pty``), one :mod:`sim_bus.dxl.endpoints`
endpoint per chain (a pty like ``/dev/pts/5``, or ``socket://127.0.0.1:PORT`` with chain *k*
on ``tcp_port + k``), and one loop (a thread with :meth:`RobotServer.start`, or the caller's
thread with :meth:`RobotServer.run`, which stops cleanly on SIGINT/SIGTERM). Each turn:

1. the simulation is advanced to ``realtime_factor`` times the wall time since the start
   (``time.monotonic_ns``), at most ``batch_steps`` 1 ms steps (default one) before the
   endpoints are served again; when it falls behind by more than ``max_catchup_s`` the excess
   is dropped, not replayed, and counted in ``skipped_steps`` (``sim_s`` / ``wall_s`` tell the
   achieved rate);
2. bytes from a client are executed at once by the chain, against the state of the last step
   (at most one step old), and the replies are sent back immediately (no wire-time hold): a
   request never waits for physics (a 1 ms step costs ~0.4 ms here; five of them before a
   reply made the Sync Read answer in p50 3.3 ms, past a 5 ms cycle's read timeout);
3. a partial packet is dropped after ``inter_byte_timeout_s`` of silence (dynamixel.md 1.1);
4. ``select`` waits for bytes or for the next step that is due, at most ``poll_s``.

Frames of the sensor nodes go out only while the host has the CAN channel open (``O``), as
from a USB-CAN adapter. Without ``can_pty`` the sensor nodes send on an in-process channel
nobody outside can read. Tests that touch a served chain hold :attr:`RobotServer.lock`.
"""

from __future__ import annotations

import contextlib
import gc
import os
import select
import signal
import threading
import time
from typing import Literal

from sim_bus.dxl.endpoints import Endpoint, PtyEndpoint, TcpEndpoint
from sim_bus.dxl.errors import ServerError
from sim_bus.robot.config import STEP_NS, RobotSimConfig
from sim_bus.robot.errors import RobotSimError
from sim_bus.robot.sim import RobotSim
from sim_bus.sensors import SlcanPtyServer


class RobotServer:
    """The robot behind ptys / TCP ports and an SLCAN pty (see the module docstring)."""

    def __init__(
        self,
        config: RobotSimConfig | None = None,
        *,
        seed: int = 0,
        kind: Literal["pty", "tcp"] = "pty",
        tcp_port: int = 0,
        can_pty: bool = True,
        realtime_factor: float = 1.0,
        batch_steps: int = 1,
        max_catchup_s: float = 0.1,
        poll_s: float = 2e-3,
        inter_byte_timeout_s: float = 1.5e-3,
    ) -> None:
        if not realtime_factor > 0.0:
            raise RobotSimError(f"realtime factor {realtime_factor}: must be > 0")
        if kind not in ("pty", "tcp"):
            raise RobotSimError(f"endpoint kind {kind!r}: 'pty' or 'tcp'")
        self.realtime_factor = realtime_factor
        self.batch_steps = max(1, batch_steps)
        self.max_catchup_steps = max(1, round(max_catchup_s * 1e9 / STEP_NS))
        self.poll_s = poll_s
        self.inter_byte_timeout_ns = round(inter_byte_timeout_s * 1e9)
        self.lock = threading.RLock()
        self.skipped_steps = 0
        self.wall_s = 0.0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._closed = False
        self.can_server: SlcanPtyServer | None = None
        self.endpoints: dict[str, Endpoint] = {}
        self.sim: RobotSim | None = None
        self._wake_read, self._wake_write = os.pipe()
        try:
            self.can_server = SlcanPtyServer() if can_pty else None
            self.sim = RobotSim(config=config, seed=seed, can_bus=self.can_server)
            for k, name in enumerate(self.sim.chains):
                port = tcp_port + k if tcp_port else 0
                self.endpoints[name] = PtyEndpoint() if kind == "pty" else TcpEndpoint(port)
        except (ServerError, OSError) as exc:
            self.close()
            raise RobotSimError(f"robot server: cannot open the endpoints: {exc}") from exc
        except BaseException:
            self.close()
            raise
        self._by_fd = {fd: name for name, e in self.endpoints.items() for fd in e.read_fds()}
        self._last_rx_ns = dict.fromkeys(self.endpoints, 0)

    @property
    def addresses(self) -> list[tuple[str, str]]:
        """``(name, where to connect)``: each chain's pty path or URL, then ``("can", pty)``."""
        out = [(name, endpoint.address) for name, endpoint in self.endpoints.items()]
        if self.can_server is not None:
            out.append(("can", self.can_server.tty_path))
        return out

    @property
    def sim_s(self) -> float:
        """Simulated time so far [s]."""
        return self.sim.time_s if self.sim is not None else 0.0

    # --- lifecycle ----------------------------------------------------------------------
    def start(self) -> RobotServer:
        """Serve in a daemon thread until :meth:`stop`."""
        if self._thread is not None:
            raise RobotSimError("robot server already started")
        self._thread = threading.Thread(target=self.serve, name="robot server", daemon=True)
        self._thread.start()
        return self

    def stop(self, timeout_s: float = 5.0) -> None:
        """Stop the loop (bounded wait) and close everything."""
        self._wake()
        if self._thread is not None:
            self._thread.join(timeout_s)
            if self._thread.is_alive():
                raise RobotSimError(f"robot server thread did not stop within {timeout_s} s")
        self.close()

    def run(self, duration_s: float | None = None) -> None:
        """Serve in this (main) thread until SIGINT/SIGTERM or ``duration_s`` [s]; then close."""

        def on_signal(signum: int, frame: object) -> None:
            self._wake()

        previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        # The serving process's own loop: everything built so far (PyBullet, the models, the
        # tables) into the collector's permanent generation, so that a full collection scans
        # only what the loop made (one took 14-21 ms here, longer than a 5 ms cycle's reply
        # window). Not in :meth:`start`: a thread must not change its host process's collector.
        gc.collect()
        gc.freeze()
        try:
            self.serve(duration_s)
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)
            self.close()

    def _wake(self) -> None:
        self._stop.set()
        with contextlib.suppress(OSError):
            os.write(self._wake_write, b"x")

    def close(self) -> None:
        """Close the endpoints, the simulator and the SLCAN server (idempotent)."""
        if self._closed:
            return
        self._closed = True
        for endpoint in self.endpoints.values():
            endpoint.close()
        if self.sim is not None:
            self.sim.close()
        if self.can_server is not None:
            self.can_server.shutdown()
        for fd in (self._wake_read, self._wake_write):
            with contextlib.suppress(OSError):
                os.close(fd)

    def __enter__(self) -> RobotServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    # --- the loop -----------------------------------------------------------------------
    def serve(self, duration_s: float | None = None) -> None:
        """The loop (see the module docstring); returns when stopped or after ``duration_s``."""
        start = time.monotonic_ns()
        end = None if duration_s is None else start + round(duration_s * 1e9)
        self._t0_ns, self._base_steps = start, self.sim.step_count if self.sim else 0
        while not self._stop.is_set():
            now = time.monotonic_ns()
            if end is not None and now >= end:
                break
            self._catch_up(now)
            self._idle_flush(now)
            writers = [fd for e in self.endpoints.values() if (fd := e.write_fd()) is not None]
            readers = [self._wake_read, *self._by_fd]
            ready, writable, _ = select.select(readers, writers, [], self._timeout_s())
            for fd in ready:
                self._on_readable(fd)
            for endpoint in self.endpoints.values():
                if endpoint.write_fd() in writable:
                    endpoint.flush()
        self.wall_s = (time.monotonic_ns() - start) * 1e-9

    def _due_steps(self, now: int) -> int:
        target = int((now - self._t0_ns) * self.realtime_factor) // STEP_NS
        assert self.sim is not None
        return target - (self.sim.step_count - self._base_steps) - self.skipped_steps

    def _catch_up(self, now: int) -> None:
        due = self._due_steps(now)
        if due > self.max_catchup_steps:
            self.skipped_steps += due - self.max_catchup_steps
            due = self.max_catchup_steps
        if due > 0:
            assert self.sim is not None
            with self.lock:
                self.sim.advance(min(due, self.batch_steps) * STEP_NS)

    def _timeout_s(self) -> float:
        due = self._due_steps(time.monotonic_ns())
        if due > 0:
            return 0.0
        wall_per_step_s = STEP_NS * 1e-9 / self.realtime_factor
        return min(self.poll_s, (1 - due) * wall_per_step_s)

    def _on_readable(self, fd: int) -> None:
        if fd == self._wake_read:
            with contextlib.suppress(OSError):
                os.read(self._wake_read, 64)
            return
        name = self._by_fd[fd]
        endpoint = self.endpoints[name]
        data = endpoint.on_readable(fd)
        self._by_fd = {f: n for n, e in self.endpoints.items() for f in e.read_fds()}
        if not data:
            return
        # Executed at once against the last step's state (at most one step old): catching up
        # first would hold the reply for a physics step, ~0.4 ms per chain on these machines.
        self._last_rx_ns[name] = time.monotonic_ns()
        assert self.sim is not None
        with self.lock:
            replies = self.sim.chains[name].receive(data)
        if replies:
            endpoint.send(replies)

    def _idle_flush(self, now: int) -> None:
        assert self.sim is not None
        for name, chain in self.sim.chains.items():
            if chain.parser.buffered and now - self._last_rx_ns[name] > self.inter_byte_timeout_ns:
                with self.lock:
                    chain.flush()
