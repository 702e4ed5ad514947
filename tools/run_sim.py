"""Lockstep glue: the simulated robot and the application on it, in one process.

``firmware_py`` never imports the simulator, so this is where they meet: a
:class:`sim_bus.robot.RobotSim` gives the application its chains' in-process transports (in
the description's chain order), its CAN channel (``virtual:...``) and its ``advance``, which the
application's :class:`~firmware_py.runtime.clock.SimClock` calls once per cycle::

    with LockstepRun(AppConfig(run=RunConfig(duration_s=10.0)), seed=0) as run:
        summary = run.run()
        run.sim.plant.base_pose()              # the world, after the run

``description`` is the robot the application expects (by default the simulator's own; a
simulator built from another description plays a robot that does not match it).
``on_cycle(sim)`` is called after every advance (before the cycle's bus read): fault injection
at a chosen time, ground-truth sampling, draining the telemetry ring in step with the loop.
"""

from __future__ import annotations

from collections.abc import Callable
from types import TracebackType

from firmware_py.app import AppConfig, Application, RunSummary, SimBackend, StageFactory
from firmware_py.app import standing_stages as default_stages
from protocol.robot import RobotDescription
from sim_bus.robot import RobotSim, RobotSimConfig


class LockstepRun:
    """A RobotSim and an Application wired together (see the module docstring)."""

    def __init__(
        self,
        config: AppConfig,
        *,
        seed: int = 0,
        sim_config: RobotSimConfig | None = None,
        description: RobotDescription | None = None,
        sim: RobotSim | None = None,
        stages: StageFactory = default_stages,
        on_cycle: Callable[[RobotSim], None] | None = None,
        log: Callable[[str], None] | None = None,
    ) -> None:
        self.sim = sim if sim is not None else RobotSim(description, None, sim_config, seed)
        self.on_cycle = on_cycle
        d = description if description is not None else self.sim.description
        backend = SimBackend(
            [self.sim.transports[name] for name in d.chains],
            f"virtual:{self.sim.can_channel}",
            self._advance,
        )
        options = {} if log is None else {"log": log}
        self.app = Application(config, backend, description=d, stages=stages, **options)

    def _advance(self, dt_ns: int) -> None:
        self.sim.advance(dt_ns)
        if self.on_cycle is not None:
            self.on_cycle(self.sim)

    def run(self) -> RunSummary:
        """Run the application to its end (StartupError if start-up refuses)."""
        return self.app.run()

    def close(self) -> None:
        self.sim.close()

    def __enter__(self) -> LockstepRun:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def run_sim(config: AppConfig, *, seed: int = 0, **options: object) -> RunSummary:
    """One lockstep run with a fresh simulator (closed afterwards); its summary."""
    with LockstepRun(config, seed=seed, **options) as run:  # type: ignore[arg-type]
        return run.run()
