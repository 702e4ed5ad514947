"""Suite-wide options: hardware tests are opt-in with ``--hw-port``."""

from __future__ import annotations

import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--hw-port",
        action="append",
        default=[],
        help="serial port of a real DYNAMIXEL chain (e.g. /dev/ttyUSB0); enables tests marked hw",
    )


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--hw-port"):
        return
    skip = pytest.mark.skip(reason="needs real hardware: pass --hw-port /dev/ttyUSBn")
    for item in items:
        if "hw" in item.keywords:
            item.add_marker(skip)


@pytest.fixture
def hw_ports(request: pytest.FixtureRequest) -> list[str]:
    """The serial ports given with ``--hw-port``."""
    return list(request.config.getoption("--hw-port"))
