"""Tools for the person at the desk: telemetry monitor, recorder, plots and replay.

``host`` sees the robot only through telemetry.
"""

from host.errors import HostError

__all__ = ["HostError"]
