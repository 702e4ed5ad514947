"""The ``dxl`` bus tool: scan, ping, read, write, dump, monitor and configure DYNAMIXEL motors.

Works on any port :class:`firmware_py.bus.SerialTransport` opens (``/dev/ttyUSB0``, a pty of
``strider sim serve``, ``socket://127.0.0.1:PORT``, ``loop://``). Entry point:
:func:`tools.dxl.cli.main`; one module per small group of subcommands.
"""
