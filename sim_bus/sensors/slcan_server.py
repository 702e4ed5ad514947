"""A USB-CAN adapter on a pty: the simulator's end of python-can's ``slcan`` interface.

The server opens ``os.openpty()``, puts both ends in raw mode, keeps the master fd and the
slave fd (so the master never sees a hang-up between clients) and hands out
``tty_path = os.ttyname(slave)``. Another process then connects with
``can.Bus(interface="slcan", channel=tty_path, sleep_after_open=0, timeout=0)`` exactly as to a
CANable. A daemon thread serves the master: it answers the SLCAN commands (``S0``..``S8``,
``s``, ``O``, ``L``, ``C``, ``V``, ``v``, ``N``, ``F``, ``Z0``/``Z1``, ``M``/``m``, the empty
line) and queues the frames the host transmits. The server is also a ``can.BusABC``, so the
sensor nodes send through it like through any bus: a frame becomes a ``tIIILDD..`` line while
the host has the channel open and is dropped (counted) while it is closed, as by an adapter.

Writes never block: lines wait in a bounded transmit buffer (4 KiB, ~190 frames, ~50 ms at the
default rates, like an adapter's FIFO) while the host is slow to read; a frame that does not fit
is dropped and counted as an overrun (reported by ``F`` as bit 3), so a host that stalls gets
fresh frames afterwards rather than a backlog.
"""

from __future__ import annotations

import contextlib
import os
import queue
import select
import threading
import time
import tty

import can

from protocol.can.errors import SlcanError
from protocol.can.slcan import (
    BITRATE_COMMANDS,
    ERROR,
    FRAME_KINDS,
    OK,
    LineSplitter,
    SlcanFrame,
    format_frame,
    parse_frame,
)
from sim_bus.sensors.errors import SensorSimError

STATUS_DATA_OVERRUN = 0x08
"""Bit of the ``F`` status reply: frames were lost since the last ``F``."""


class SlcanPtyServer(can.BusABC):
    """Serves the SLCAN protocol on a fresh pty until :meth:`shutdown` (also a context manager)."""

    def __init__(
        self,
        *,
        tx_buffer_bytes: int = 4096,
        rx_queue_frames: int = 256,
        poll_interval_s: float = 0.05,
        version: str = "1013",
        serial_number: str = "STRD",
        **kwargs: object,
    ) -> None:
        master, slave = os.openpty()
        for fd in (master, slave):
            tty.setraw(fd)
        os.set_blocking(master, False)
        self._master, self._slave = master, slave
        self._wake_read, self._wake_write = os.pipe()
        self.tty_path = os.ttyname(slave)
        self._lock = threading.Lock()
        self._tx = bytearray()
        self._tx_limit = tx_buffer_bytes
        self._rx: queue.Queue[can.Message] = queue.Queue(rx_queue_frames)
        self._splitter = LineSplitter()
        self._poll_interval_s = poll_interval_s
        self._version, self._serial_number = version, serial_number
        self._opened = threading.Event()
        self._stop = threading.Event()
        self.listen_only = False
        self.timestamps = False
        self.bitrate_bps: int | None = None
        self.frames_sent = 0
        self.frames_dropped_closed = 0
        self.frames_overrun = 0
        self.frames_received = 0
        self.frames_rx_dropped = 0
        self.bad_lines = 0
        self._overrun_since_status = False
        self._started_ns = time.monotonic_ns()
        self.channel_info = f"SLCAN server on {self.tty_path}"
        super().__init__(channel=self.tty_path, **kwargs)
        self._thread = threading.Thread(target=self._serve, name=self.channel_info, daemon=True)
        self._thread.start()

    @property
    def is_open(self) -> bool:
        """Whether the host has opened the CAN channel (``O`` or ``L``) and not closed it."""
        return self._opened.is_set()

    def wait_open(self, timeout_s: float) -> bool:
        """Wait up to ``timeout_s`` [s] for the host to open the channel; whether it did."""
        return self._opened.wait(timeout_s)

    # -- the bus side: frames from the simulated sensors to the host -------------------------

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        """Report ``msg`` to the host as an SLCAN line (dropped while the channel is closed)."""
        if not self._opened.is_set():
            self.frames_dropped_closed += 1
            return
        line = format_frame(
            SlcanFrame(
                msg.arbitration_id, bytes(msg.data), msg.is_extended_id, msg.is_remote_frame
            ),
            self._timestamp_ms(),
        )
        with self._lock:
            if len(self._tx) + len(line) > self._tx_limit:
                self.frames_overrun += 1
                self._overrun_since_status = True
                return
            self._tx += line
            self._flush_locked()
        self.frames_sent += 1

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        """A frame the host transmitted, or None after ``timeout`` [s]."""
        try:
            if timeout is not None and timeout <= 0:
                return self._rx.get_nowait(), False
            return self._rx.get(timeout=timeout), False
        except queue.Empty:
            return None, False

    def shutdown(self) -> None:
        """Stop the thread (bounded), close the pty and the wake-up pipe."""
        if self._is_shutdown:
            return
        super().shutdown()
        self._stop.set()
        with contextlib.suppress(OSError):
            os.write(self._wake_write, b"x")
        self._thread.join(timeout=max(2.0, 10 * self._poll_interval_s))
        if self._thread.is_alive():
            raise SensorSimError(f"{self.channel_info}: serving thread did not stop")
        for fd in (self._master, self._slave, self._wake_read, self._wake_write):
            os.close(fd)

    # -- the serving thread ----------------------------------------------------------------

    def _timestamp_ms(self) -> int | None:
        if not self.timestamps:
            return None
        return ((time.monotonic_ns() - self._started_ns) // 1_000_000) % 60000

    def _flush_locked(self) -> None:
        """Write as much of the transmit buffer as the pty takes now (caller holds the lock)."""
        while self._tx:
            try:
                written = os.write(self._master, self._tx)
            except BlockingIOError:
                return
            del self._tx[:written]

    def _reply(self, data: bytes) -> None:
        with self._lock:
            self._tx += data
            self._flush_locked()

    def _serve(self) -> None:
        while not self._stop.is_set():
            with self._lock:
                writers = [self._master] if self._tx else []
            readable, writable, _ = select.select(
                [self._master, self._wake_read], writers, [], self._poll_interval_s
            )
            if self._wake_read in readable:
                os.read(self._wake_read, 64)
            if self._master in readable:
                try:
                    chunk = os.read(self._master, 4096)
                except BlockingIOError:
                    chunk = b""
                for line in self._splitter.feed(chunk):
                    self._reply(self._answer(line))
            if writable:
                with self._lock:
                    self._flush_locked()

    def _answer(self, line: str) -> bytes:
        """The reply to one command line (terminator removed)."""
        command = line[:1]
        if command in FRAME_KINDS:
            return self._host_frame(line)
        if line == "":
            return OK
        if line in BITRATE_COMMANDS or command == "s":
            if self._opened.is_set():
                return ERROR
            self.bitrate_bps = BITRATE_COMMANDS.get(line)
            return OK
        if line in ("O", "L"):
            self.listen_only = line == "L"
            self._opened.set()
            return OK
        if line == "C":
            self._opened.clear()
            return OK
        if line in ("V", "v"):
            return f"{line}{self._version}\r".encode("ascii")
        if line == "N":
            return f"N{self._serial_number}\r".encode("ascii")
        if line == "F":
            flags = STATUS_DATA_OVERRUN if self._overrun_since_status else 0
            self._overrun_since_status = False
            return f"F{flags:02X}\r".encode("ascii")
        if line in ("Z0", "Z1"):
            self.timestamps = line == "Z1"
            return OK
        if command in ("M", "m"):
            return OK  # acceptance code and mask: this adapter passes every frame
        self.bad_lines += 1
        return ERROR

    def _host_frame(self, line: str) -> bytes:
        """Queue a frame the host transmits; ``z``/``Z`` if accepted, BEL if not."""
        if not self._opened.is_set() or self.listen_only:
            return ERROR
        try:
            frame = parse_frame(line)
        except SlcanError:
            self.bad_lines += 1
            return ERROR
        message = can.Message(
            timestamp=time.time(),
            arbitration_id=frame.arbitration_id,
            is_extended_id=frame.extended,
            is_remote_frame=frame.remote,
            dlc=len(frame.data),
            data=None if frame.remote else frame.data,
            channel=self.tty_path,
        )
        try:
            self._rx.put_nowait(message)
        except queue.Full:
            self.frames_rx_dropped += 1
            return ERROR
        self.frames_received += 1
        return b"Z\r" if frame.extended else b"z\r"
