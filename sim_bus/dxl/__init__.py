"""Emulated DYNAMIXEL PRO / P-series motors on virtual RS-485 chains.

* :mod:`~sim_bus.dxl.device` — :class:`Device`: one motor (control table memory with the
  device's rules, instruction semantics, hardware errors), built from ``protocol.tables`` data;
* :mod:`~sim_bus.dxl.motor`, :mod:`~sim_bus.dxl.profile` — its current/velocity/position loops,
  :mod:`~sim_bus.dxl.parameters` their parameters from the table, :mod:`~sim_bus.dxl.thermal`
  the thermal and electrical model; :mod:`~sim_bus.dxl.joint_model` — :class:`JointModel`,
  the stand-alone joint it drives until a physics plant joint is attached;
* :mod:`~sim_bus.dxl.chain`, :mod:`~sim_bus.dxl.reads` — :class:`Chain`: several motors on one
  bus, broadcast rules, ordered group reads, wire-time records (:mod:`~sim_bus.dxl.wire`);
  :mod:`~sim_bus.dxl.fastpath` its hot-path parser, decoder and reply builder;
* :mod:`~sim_bus.dxl.faults` — :class:`FaultInjector`: seeded, scriptable faults per motor;
* :mod:`~sim_bus.dxl.transport` — :class:`InProcessTransport`, the lockstep wire;
* :mod:`~sim_bus.dxl.server` — :class:`BusServer`: chains on ptys or 127.0.0.1 TCP sockets
  for a separate process (ROBOTIS's SDK, pyserial ``socket://``), paced in real time;
* :mod:`~sim_bus.dxl.spec` — ``"H54-200-S500-R:1-6;PH54-200-S500-R:7"`` -> chains.

Quick start (in-process)::

    from sim_bus.dxl import InProcessTransport, build_chains, parse_motors
    chain, = build_chains(parse_motors("H54-200-S500-R:1-3"), seed=1)
    wire = InProcessTransport(chain)   # a protocol.transport.Transport
    chain.advance(0.005)               # run the motors' 1 kHz loops for one 5 ms cycle

A physics plant takes over a motor's joint with ``chain.attach_joint(dxl_id, plant_joint)``
(any :class:`sim_bus.joint.Joint`); the plant then integrates it, and calls
``chain.advance(dt)`` once per physics step before stepping itself.
"""

from sim_bus.dxl.chain import Chain
from sim_bus.dxl.config import DeviceConfig, LoopScaling
from sim_bus.dxl.device import Device, Outcome
from sim_bus.dxl.errors import DxlSimError, ServerError, SpecError, UnknownMotorError
from sim_bus.dxl.faults import FaultDecision, FaultInjector, FaultKind, FaultRule
from sim_bus.dxl.joint_model import JointModel, JointModelConfig, default_joint_config
from sim_bus.dxl.server import BusServer
from sim_bus.dxl.spec import ChainSpec, FaultSpec, build_chains, parse_fault, parse_motors
from sim_bus.dxl.transport import InProcessTransport
from sim_bus.dxl.wire import Reply, Transaction

__all__ = [
    "BusServer",
    "Chain",
    "ChainSpec",
    "Device",
    "DeviceConfig",
    "DxlSimError",
    "FaultDecision",
    "FaultInjector",
    "FaultKind",
    "FaultRule",
    "FaultSpec",
    "InProcessTransport",
    "JointModel",
    "JointModelConfig",
    "LoopScaling",
    "Outcome",
    "Reply",
    "ServerError",
    "SpecError",
    "Transaction",
    "UnknownMotorError",
    "build_chains",
    "default_joint_config",
    "parse_fault",
    "parse_motors",
]
