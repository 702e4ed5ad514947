"""The cycle benchmark's split by stage: what is wrapped, where the time goes, I/O excluded."""

from __future__ import annotations

from types import SimpleNamespace

from tools.benchmarks.cycle_stages import STAGES, StageTimer, format_split


class Transport:
    spent_ns = 0


def fake_executive(transport: Transport) -> SimpleNamespace:
    calls: list[str] = []

    def stage(name: str, io_ns: int = 0):
        def run(*args: object) -> str:
            calls.append(name)
            transport.spent_ns += io_ns  # time "inside the transport" during the call
            return name

        return run

    executive = SimpleNamespace(
        bus=SimpleNamespace(read=stage("read", io_ns=10**12), write=stage("write")),
        sensors=SimpleNamespace(drain=stage("drain")),
        estimator=SimpleNamespace(update=stage("update")),
        planner=SimpleNamespace(plan=stage("plan")),
        controller=SimpleNamespace(compute=stage("compute")),
        safety=SimpleNamespace(step=stage("step")),
        telemetry=None,  # no telemetry: left alone, reads 0
    )
    executive.calls = calls
    return executive


def test_each_stage_is_timed_in_its_cycle_less_the_transport_time() -> None:
    transport = Transport()
    executive = fake_executive(transport)
    timer = StageTimer(4, [transport])
    timer.install(executive)
    assert timer.installed
    for cycle in range(3):
        timer.cycle = cycle
        assert executive.bus.read() == "read"  # the wrapped method's result passes through
        executive.sensors.drain()
        executive.estimator.update()
        if cycle == 0:
            executive.planner.plan()
        executive.controller.compute()
        executive.safety.step()
        executive.bus.write()
    assert executive.calls.count("read") == 3
    rows = {name: row for row, (name, _, _) in enumerate(STAGES)}
    # The read's "transport" took 1000 s it did not spend: subtracted, the stage reads < 0.
    assert (timer.ns[rows["bus_read"], 0:3] < 0).all()
    for name in ("sensors", "estimate", "control", "safety", "bus_write"):
        assert (timer.ns[rows[name], 0:3] > 0).all(), name
    assert timer.ns[rows["plan"], 0] > 0 and (timer.ns[rows["plan"], 1:3] == 0).all()
    assert (timer.ns[:, 3] == 0).all() and (timer.ns[rows["telemetry"]] == 0).all()
    split = timer.split_us(0, 3)
    assert list(split) == [name for name, _, _ in STAGES]
    assert split["plan"]["cycles_run"] == 1 and split["control"]["cycles_run"] == 3
    assert split["telemetry"] == {"median_us": 0.0, "mean_us": 0.0, "cycles_run": 0}
    line = format_split(split)
    assert line.startswith("  per stage, median us: bus_read") and "telemetry 0" in line


def test_cycles_past_the_capacity_are_not_recorded() -> None:
    transport = Transport()
    executive = fake_executive(transport)
    timer = StageTimer(2, [transport])
    timer.install(executive)
    timer.cycle = 5
    executive.controller.compute()
    assert not timer.ns.any()
