"""Opt-in hardware test: ping every ID on each ``--hw-port`` (skipped without one).

Run with ``python -m pytest tests/firmware_py/bus/test_hw_client.py --hw-port /dev/ttyUSB0``
(several ``--hw-port`` allowed); ``STRIDER_HW_BAUD`` sets the rate (default 1000000). Only
pings are sent: nothing on the motors changes. The FTDI latency timer is read and the reply
margin widened for it, so a 16 ms adapter still finds every motor (slowly).
"""

from __future__ import annotations

import os

import pytest

from firmware_py.bus import DxlClient, ReplyTiming, SerialTransport, read_latency_timer
from firmware_py.bus.latency import latency_warning, reply_margin_s


@pytest.mark.hw
def test_ping_every_id_on_each_port(hw_ports: list[str]) -> None:
    baud = int(os.environ.get("STRIDER_HW_BAUD", "1000000"))
    for port in hw_ports:
        timer = read_latency_timer(port)
        warning = latency_warning(timer)
        if warning:
            print(warning)
        timing = ReplyTiming(margin_s=reply_margin_s(timer, 0.010))
        with SerialTransport(port, baud) as transport:
            client = DxlClient(transport, baud_bps=baud, timing=timing)
            result = client.scan()
        for reply in result.found:
            print(f"{port}: ID {reply.dxl_id} {reply.model_name} firmware {reply.firmware_version}")
        assert not result.errors, [str(e) for e in result.errors]
        assert result.found, f"{port}: no motor answered at {baud} bps"
        assert all(reply.model is not None for reply in result.found)
