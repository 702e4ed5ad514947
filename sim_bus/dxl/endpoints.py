"""Where a separate process reaches a chain: a pty, or a TCP socket on 127.0.0.1.

* :class:`PtyEndpoint` — ``os.openpty()``, raw mode on both ends, the master kept by the
  server and the slave fd held open too (so the master never sees a hang-up between clients);
  ``address`` is ``os.ttyname(slave)``, e.g. ``/dev/pts/5``: open it like ``/dev/ttyUSB0``
  (pyserial, ROBOTIS's ``PortHandler``). A pty ignores the baud rate; timing is modelled.
* :class:`TcpEndpoint` — a listening socket on 127.0.0.1 (port 0: any free port); ``address``
  is the pyserial URL ``socket://127.0.0.1:PORT``. One client at a time (a bus has one
  master): a second connection is closed at once.

Both are non-blocking and buffer what the client has not read yet, up to ``max_buffer``
bytes (older bytes are dropped and counted in ``dropped_bytes``, as by an overrun adapter).
"""

from __future__ import annotations

import contextlib
import os
import socket
import tty

from sim_bus.dxl.errors import ServerError

LOOPBACK = "127.0.0.1"


class Endpoint:
    """Common buffering; subclasses provide the fds and the raw I/O."""

    address: str

    def __init__(self, max_buffer: int) -> None:
        self._out = bytearray()
        self.max_buffer = max_buffer
        self.dropped_bytes = 0

    def read_fds(self) -> list[int]:
        raise NotImplementedError

    def write_fd(self) -> int | None:
        """The fd to watch for writability, or None when nothing is pending."""
        raise NotImplementedError

    def on_readable(self, fd: int) -> bytes:
        """Bytes the client sent (empty if none, or on a connection event)."""
        raise NotImplementedError

    def _raw_write(self, data: bytearray) -> int:
        raise NotImplementedError

    def send(self, data: bytes) -> None:
        """Queue ``data`` for the client and write what fits now."""
        self._out += data
        excess = len(self._out) - self.max_buffer
        if excess > 0:
            del self._out[:excess]
            self.dropped_bytes += excess
        self.flush()

    def flush(self) -> None:
        while self._out:
            try:
                written = self._raw_write(self._out)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                self._out.clear()  # client gone: nothing to deliver to
                return
            if written <= 0:
                return
            del self._out[:written]

    def close(self) -> None:
        raise NotImplementedError


class PtyEndpoint(Endpoint):
    """A fake serial port (see the module docstring)."""

    def __init__(self, *, max_buffer: int = 65536) -> None:
        super().__init__(max_buffer)
        try:
            master, slave = os.openpty()
        except OSError as exc:
            raise ServerError(f"cannot open a pty: {exc}") from exc
        for fd in (master, slave):
            tty.setraw(fd)
        os.set_blocking(master, False)
        self._master, self._slave = master, slave
        self.address = os.ttyname(slave)

    def read_fds(self) -> list[int]:
        return [self._master]

    def write_fd(self) -> int | None:
        return self._master if self._out else None

    def on_readable(self, fd: int) -> bytes:
        try:
            return os.read(self._master, 4096)
        except (BlockingIOError, InterruptedError):
            return b""
        except OSError:
            return b""  # EIO while no client has the slave open

    def _raw_write(self, data: bytearray) -> int:
        return os.write(self._master, data)

    def close(self) -> None:
        for fd in (self._master, self._slave):
            with contextlib.suppress(OSError):
                os.close(fd)


class TcpEndpoint(Endpoint):
    """A loopback TCP port for pyserial ``socket://`` clients (see the module docstring)."""

    def __init__(self, port: int = 0, *, max_buffer: int = 65536) -> None:
        super().__init__(max_buffer)
        listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            listener.bind((LOOPBACK, port))
        except OSError as exc:
            listener.close()
            raise ServerError(f"cannot listen on {LOOPBACK}:{port}: {exc}") from exc
        listener.listen(1)
        listener.setblocking(False)
        self._listener = listener
        self._client: socket.socket | None = None
        self.port = listener.getsockname()[1]
        self.address = f"socket://{LOOPBACK}:{self.port}"
        self.refused = 0
        #: Set when the client disconnected since the last look (the line went idle).
        self.disconnected = False

    def read_fds(self) -> list[int]:
        fds = [self._listener.fileno()]
        if self._client is not None:
            fds.append(self._client.fileno())
        return fds

    def write_fd(self) -> int | None:
        return self._client.fileno() if self._client is not None and self._out else None

    def on_readable(self, fd: int) -> bytes:
        if fd == self._listener.fileno():
            self._accept()
            return b""
        if self._client is None:
            return b""
        try:
            data = self._client.recv(4096)
        except (BlockingIOError, InterruptedError):
            return b""
        except OSError:
            data = b""
        if not data:
            self._drop_client()
        return data

    def _accept(self) -> None:
        try:
            conn, _ = self._listener.accept()
        except (BlockingIOError, InterruptedError):
            return
        if self._client is not None:
            conn.close()
            self.refused += 1
            return
        conn.setblocking(False)
        conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._client = conn
        self._out.clear()

    def _drop_client(self) -> None:
        if self._client is not None:
            self._client.close()
        self._client = None
        self._out.clear()
        self.disconnected = True

    def _raw_write(self, data: bytearray) -> int:
        if self._client is None:
            self._out.clear()
            return 0
        return self._client.send(data)

    def close(self) -> None:
        self._drop_client()
        self._listener.close()
