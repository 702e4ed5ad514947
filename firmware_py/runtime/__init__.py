"""The 200 Hz cyclic runtime: clock, executive, stage interfaces, safety.

- :mod:`~firmware_py.runtime.clock`: ``Clock``, ``CycleTiming``, lockstep ``SimClock``;
  :mod:`~firmware_py.runtime.wall_clock`: ``WallClock``;
  :mod:`~firmware_py.runtime.realtime`: optional SCHED_FIFO / affinity / mlockall;
  :mod:`~firmware_py.runtime.clock_bench`: period error of a clock (``strider bench clock``).
- :mod:`~firmware_py.runtime.executive`: ``Executive``, ``TICK_SEQUENCE``, ``install_stop_signals``;
  :mod:`~firmware_py.runtime.interfaces` and :mod:`~firmware_py.runtime.controller`: the stages.
- :mod:`~firmware_py.runtime.safety`, ``safety_table``, ``fault_monitor``: the state machine.
- :mod:`~firmware_py.runtime.state`: the preallocated state shared by the stages.
"""
