"""Fixtures of the emulated DYNAMIXEL bus tests (helpers in ``emu_bus.py``)."""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import nullcontext

import pytest
from emu_bus import Bus, BusFactory, InProcessLink, PtyLink

from sim_bus.dxl import BusServer, DeviceConfig, build_chains
from sim_bus.dxl.spec import parse_motors


@pytest.fixture(params=["inprocess", "pty"])
def bus_factory(request: pytest.FixtureRequest) -> Iterator[BusFactory]:
    """``bus_factory(spec="H54-200-S500-R:1-3", **build_chains kwargs) -> Bus``."""
    cleanups: list[Callable[[], None]] = []

    def make(spec: str = "H54-200-S500-R:1,2,3", **kwargs: object) -> Bus:
        kwargs.setdefault("config", DeviceConfig(current_noise_a=0.0))
        (chain,) = build_chains(parse_motors(spec), **kwargs)  # type: ignore[arg-type]
        if request.param == "inprocess":
            return Bus(chain, InProcessLink(chain), nullcontext())
        server = BusServer([chain], poll_s=0.002).start()
        link = PtyLink(server.addresses[0])
        cleanups.append(server.stop)
        cleanups.append(link.close)
        return Bus(chain, link, server.lock)

    yield make
    for cleanup in reversed(cleanups):
        cleanup()


@pytest.fixture(autouse=True)
def _fast_thread_switching() -> Iterator[None]:
    """Hand the GIL over quickly between a server thread and a polling client."""
    previous = sys.getswitchinterval()
    sys.setswitchinterval(0.0005)
    yield
    sys.setswitchinterval(previous)
