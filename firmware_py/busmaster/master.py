"""The bus master: every RS-485 chain of the robot, one Transport each.

:class:`DxlBusMaster` implements the runtime's ``BusMaster`` stage
(:mod:`firmware_py.runtime.interfaces`) over the chains of a robot description:

* :meth:`DxlBusMaster.start` — start-up of every chain (:mod:`firmware_py.busmaster.startup`);
  raises :class:`~firmware_py.busmaster.errors.StartupError` listing every problem on every
  chain, else builds the per-chain cycle (:class:`~firmware_py.busmaster.chain.ChainMaster`)
  with timeouts from the wire-time model at the rate and return delays read back;
* :meth:`DxlBusMaster.read` — every chain's Sync Read request goes out first, then the
  replies are collected chain by chain (the chains' waits overlap; they share one deadline,
  the longest chain's timeout from the start of the collection: a chain read before it waits
  up to its own timeout, a chain read after it has passed takes only what has arrived); with
  ``request_ahead``
  the requests already went out at the end of the previous cycle and only the replies are
  collected (the round trip then spans the wait between the two cycles);
* :meth:`DxlBusMaster.write` — the command by its mode (never a motor write when read-only),
  then with ``request_ahead`` the next cycle's requests;
* :meth:`DxlBusMaster.shutdown` — after the loop: Torque Enable 0 to every motor again, this
  time one by one with their status replies, so the report says which ones confirmed it.

The clock is the runtime's (``now_ns``): round trips are wall time on the robot and sim time
(0 within a lockstep cycle) in the emulator.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from firmware_py.bus import BusError, CorruptReplyError, DxlClient, NoReplyError, ReplyTiming
from firmware_py.busmaster.chain import ALERT_UNREAD, ChainMaster
from firmware_py.busmaster.config import BusMasterConfig
from firmware_py.busmaster.errors import BusMasterConfigError, BusMasterError, StartupError
from firmware_py.busmaster.frame import JointFrame
from firmware_py.busmaster.layout import ChainLayout, MotorEntry, chain_layouts
from firmware_py.busmaster.startup import ChainStart, start_chain, startup_client
from firmware_py.runtime.state import ChainStatus, JointCommand, JointState
from protocol.robot import RobotDescription
from protocol.telemetry.codes import CommandMode
from protocol.transport import Transport


@dataclass(frozen=True)
class StartupReport:
    """What start-up found, per chain: rate [bit/s], return delay [s], timeout [s], lines."""

    chains: tuple[str, ...]
    baud_bps: tuple[int, ...]
    return_delay_s: tuple[float, ...]
    read_timeout_s: tuple[float, ...]
    lines: tuple[str, ...]


class DxlBusMaster:
    """The robot's chains (see the module docstring); ``transports`` in description order."""

    def __init__(
        self,
        description: RobotDescription,
        transports: Sequence[Transport],
        now_ns: Callable[[], int],
        config: BusMasterConfig | None = None,
        *,
        read_only: bool = False,
    ) -> None:
        self.config = config if config is not None else BusMasterConfig()
        self.layouts: tuple[ChainLayout, ...] = chain_layouts(description, self.config)
        if len(transports) != len(self.layouts):
            names = ", ".join(layout.name for layout in self.layouts)
            raise BusMasterConfigError(
                f"{len(transports)} transport(s) for {len(self.layouts)} chains ({names}): "
                "give one port per chain, in the description's chain order"
            )
        self.transports = tuple(transports)
        self.read_only = read_only
        self.request_ahead = bool(self.config.request_ahead)
        self._requested = False
        self._read_window_ns = 0
        self._timeouts_ns: tuple[int, ...] = ()
        #: Time the last :meth:`read` took [ns] (the cycle's wait for the buses).
        self.read_ns = 0
        self._now_ns = now_ns
        self.chains: tuple[ChainMaster, ...] = ()
        self.frame: JointFrame | None = None
        self._joint_chain: tuple[tuple[ChainMaster, int], ...] = ()
        self.joint_count = len(description.actuated_joints)
        self.temperature_degc = np.zeros(self.joint_count)
        self._bound_chains: ChainStatus | None = None
        self._round_trips = memoryview(np.zeros(0, dtype=np.int64))

    @property
    def started(self) -> bool:
        return bool(self.chains)

    def start(self) -> StartupReport:
        """Start-up of every chain; StartupError with every problem, or the report."""
        problems, facts = [], []
        for layout, transport in zip(self.layouts, self.transports, strict=True):
            client = startup_client(transport, self.config)
            fact, found = start_chain(layout, client, self.config, read_only=self.read_only)
            facts.append(fact)
            problems += found
        if problems:
            raise StartupError(tuple(problems))
        chains = []
        frame = JointFrame(self.layouts)
        for layout, transport, fact in zip(self.layouts, self.transports, facts, strict=True):
            baud = self.config.baud_bps or fact.baud_bps
            if baud is None:
                raise BusMasterError(f"chain {layout.name}: no baud rate known")
            timing = ReplyTiming(
                return_delay_s=fact.return_delay_s,
                turnaround_s=self.config.turnaround_s,
                margin_s=self.config.reply_margin_s,
            )
            chains.append(ChainMaster(layout, transport, timing, baud, self._now_ns, frame))
            for motor in layout.motors:
                self.temperature_degc[motor.joint_index] = fact.temperature_degc[motor.dxl_id]
        self.chains = tuple(chains)
        self.frame = frame
        # One deadline for all chains' replies: the longest chain's timeout from the first read.
        self._timeouts_ns = tuple(round(c.read_timeout_s * 1e9) for c in chains)
        self._read_window_ns = max(self._timeouts_ns)
        where = {m.joint_index: (c, k) for c in chains for k, m in enumerate(c.layout.motors)}
        self._joint_chain = tuple(where[j] for j in range(self.joint_count))
        return StartupReport(
            chains=tuple(layout.name for layout in self.layouts),
            baud_bps=tuple(c.baud_bps for c in self.chains),
            return_delay_s=tuple(f.return_delay_s for f in facts),
            read_timeout_s=tuple(c.read_timeout_s for c in self.chains),
            lines=tuple(self._lines(facts)),
        )

    def _lines(self, facts: list[ChainStart]) -> list[str]:
        lines = []
        for layout, chain, fact in zip(self.layouts, self.chains, facts, strict=True):
            retried = f", {fact.retries} exchange(s) retried" if fact.retries else ""
            lines.append(
                f"chain {layout.name}: {len(layout.motors)} motors at {chain.baud_bps} bit/s, "
                f"return delay {fact.return_delay_s * 1e6:.0f} us, Sync Read {layout.block.address}"
                f"+{layout.block.length}, timeout {chain.read_timeout_s * 1e3:.2f} ms{retried}"
            )
            lines += fact.lines
        return lines

    # --- the cycle ----------------------------------------------------------------------
    def read(self, joints: JointState, chains: ChainStatus, cycle: int) -> None:
        """Sync Read every chain into ``joints`` and ``chains`` (see the module docstring)."""
        frame = self.frame
        if frame is None:
            raise BusMasterError("bus master read before start-up")
        if not self._requested:
            for chain in self.chains:
                chain.send_request()
        self._requested = False
        now = self._now_ns
        start_ns = now()
        deadline_ns = start_ns + self._read_window_ns
        if chains is not self._bound_chains:  # its arrays are never rebound
            self._round_trips = memoryview(chains.round_trip_ns)
            self._bound_chains = chains
        round_trips = self._round_trips  # element stores cheaper than numpy's
        nominal = True  # every motor fresh, no alert bit: the frame's short paths
        for k, chain in enumerate(self.chains):
            # The chain's own timeout until the shared deadline has passed, then only what
            # has arrived (the chain then reads without a timeout: see ChainMaster). A chain
            # read just before the deadline may wait past it by up to its timeout; cutting it
            # to "its timeout must still fit" gave every chain after the first one no wait at
            # all (the window is the longest timeout), and a reply due a moment later was a
            # timeout: against the served robot, 8-18 % of the arms chain's reads.
            within = now() < deadline_ns
            chain.receive(None if within else 0.0)
            round_trips[k] = chain.round_trip_ns
            if chain.errors:
                chains.errors[k] += chain.errors
            if chain.timeouts:
                chains.timeouts[k] += chain.timeouts
            if chain.alerts:
                chains.alerts[k] += chain.alerts
                nominal = False
            if chain.fresh != chain.motor_count:
                nominal = False
        frame.convert(joints, all_fresh=nominal)
        if nominal:
            frame.clear_hardware_errors()
        else:
            unread = frame.alerts_to_read()
            if unread.any():  # only when a motor newly reports a hardware problem
                for joint in np.flatnonzero(unread).tolist():
                    chain, motor = self._joint_chain[joint]
                    status = chain.read_hardware_error(motor)
                    frame.set_hardware_error(joint, status, status != ALERT_UNREAD)
        frame.error_flags_into(joints)
        self.read_ns = now() - start_ns

    def write(self, command: JointCommand, cycle: int) -> None:
        """Send ``command`` to every chain by its mode (never when read-only); then, with
        ``request_ahead``, the next cycle's Sync Read requests."""
        frame = self.frame
        if frame is None:
            return  # never started (start-up refused): nothing may be sent
        if not self.read_only:
            mode = command.mode
            raw = (
                frame.goal_raw
                if mode == CommandMode.TORQUE_OFF
                else frame.goals(command.goal_current_a)
            )
            for chain in self.chains:
                chain.write(raw, mode)
        if self.request_ahead:  # goals and the next request in one write per chain
            for chain in self.chains:
                chain.send_request()
            self._requested = True
        else:
            for chain in self.chains:
                chain.send()

    # --- after the loop -----------------------------------------------------------------
    def shutdown(self) -> tuple[str, ...]:
        """Torque off motor by motor, each confirmed by its status; the motors that did not.

        A lost or corrupt status is tried again (``startup_attempts`` in all). Nothing is sent
        when read-only or before start-up. Returns one line per motor that did not confirm
        (empty: every motor's torque is off).
        """
        if not self.started:
            return ()
        if self._requested:  # take the replies of the last request ahead off the line first
            for chain in self.chains:
                chain.receive()
            self._requested = False
        if self.read_only:
            return ()
        failed = []
        for layout, transport in zip(self.layouts, self.transports, strict=True):
            client = startup_client(transport, self.config)
            for motor in layout.motors:
                problem = self._torque_off(client, motor)
                if problem:
                    failed.append(
                        f"chain {layout.name}: ID {motor.dxl_id} ({motor.joint}): {problem}"
                    )
        for chain in self.chains:
            chain.torque_on = False
        return tuple(failed)

    def _torque_off(self, client: DxlClient, motor: MotorEntry) -> str:
        """Torque Enable 0 to ``motor``, confirmed; ``""`` or what went wrong."""
        client.set_model(motor.dxl_id, motor.model)
        for attempt in range(self.config.startup_attempts):
            try:
                client.torque(motor.dxl_id, False)
                return ""
            except (NoReplyError, CorruptReplyError) as exc:
                if attempt == self.config.startup_attempts - 1:
                    return str(exc)
            except BusError as exc:
                return str(exc)
        return "not attempted"

    # --- figures ------------------------------------------------------------------------
    def motor_counts(self) -> tuple[np.ndarray, np.ndarray]:
        """``(errors, timeouts)`` per joint in Strider's order since start (new arrays)."""
        if not self.chains:
            zeros = np.zeros(self.joint_count, dtype=np.int64)
            return zeros, zeros.copy()
        return (
            self.frame.motor_errors.astype(np.int64),
            self.frame.motor_timeouts.astype(np.int64),
        )

    @property
    def torque_on(self) -> bool:
        """True while any chain has torque enabled."""
        return any(chain.torque_on for chain in self.chains)
