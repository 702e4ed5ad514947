"""A tiny test-only bus master for the robot simulator: protocol.dxl builders and parser over
the in-process transports (what a real bus master does, without its error handling)."""

from __future__ import annotations

from protocol import tables
from protocol.dxl import Packet, StreamParser, build_ping, build_read, build_sync_write, build_write
from protocol.transport import Transport
from sim_bus.robot import RobotSim

TIMEOUT_S = 0.02


class TinyHost:
    """Ping, read and write items by name on the chains of ``sim`` (one reply at a time)."""

    def __init__(self, sim: RobotSim) -> None:
        self.sim = sim
        self.parsers = {name: StreamParser() for name in sim.transports}
        self.replies: dict[str, bytearray] = {name: bytearray() for name in sim.transports}
        self._buffer = bytearray(4096)

    def motor(self, joint: str) -> tuple[str, int, tables.Model]:
        """Chain, ID and control-table model of ``joint``'s motor."""
        motor = self.sim.description.joint(joint).motor
        assert motor is not None
        return motor.chain, motor.dxl_id, tables.model(motor.model.name)

    def transact(self, chain: str, packet: bytes) -> Packet | None:
        """Send ``packet``; the status packet that comes back, or None (timeout)."""
        transport: Transport = self.sim.transports[chain]
        transport.write(packet)
        while True:
            count = transport.read_into(self._buffer, 1, TIMEOUT_S)
            if count == 0:
                return None
            self.replies[chain] += self._buffer[:count]
            for item in self.parsers[chain].feed(self._buffer[:count]):
                if isinstance(item, Packet) and item.is_status:
                    return item

    def drain(self, chain: str) -> list[Packet]:
        """Every status packet that arrives within the timeout (e.g. a Sync Read's replies)."""
        transport: Transport = self.sim.transports[chain]
        packets = []
        while (count := transport.read_into(self._buffer, 1, TIMEOUT_S)) > 0:
            self.replies[chain] += self._buffer[:count]
            items = self.parsers[chain].feed(self._buffer[:count])
            packets += [p for p in items if isinstance(p, Packet) and p.is_status]
        return packets

    def ping(self, chain: str, dxl_id: int) -> Packet | None:
        return self.transact(chain, build_ping(dxl_id))

    def write(self, joint: str, item_name: str, value: int) -> int:
        """Write a raw value; the reply's ERR byte."""
        chain, dxl_id, model = self.motor(joint)
        item = model.item(item_name)
        reply = self.transact(chain, build_write(dxl_id, item.address, item.encode(value)))
        assert reply is not None and reply.error is not None
        return reply.error

    def read(self, joint: str, item_name: str) -> int:
        """Read a raw value (asserts a clean reply)."""
        chain, dxl_id, model = self.motor(joint)
        item = model.item(item_name)
        reply = self.transact(chain, build_read(dxl_id, item.address, item.size))
        assert reply is not None and reply.error == 0, reply
        return item.decode(reply.params)

    def sync_write(self, chain: str, item_name: str, values: dict[int, int]) -> None:
        """One Sync Write of raw values by ID (no reply)."""
        model = self.sim.chains[chain].devices[0].model
        item = model.item(item_name)
        pairs = [(dxl_id, item.encode(v)) for dxl_id, v in values.items()]
        self.sim.transports[chain].write(build_sync_write(item.address, item.size, pairs))

    def enable(self, joint: str, mode: int, *, return_delay_raw: int = 0) -> None:
        """Bus-master start-up of one motor: Return Delay, operating mode, torque on."""
        assert self.write(joint, "return_delay_time", return_delay_raw) == 0
        assert self.write(joint, "operating_mode", mode) == 0
        assert self.write(joint, "torque_enable", 1) == 0
