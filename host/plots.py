"""``strider plot``: the PNG figures of one recorded experiment.

:func:`make_plots` loads nothing itself: give it a :class:`~host.recording.Recording` (from
:func:`~host.recording.load_recording`). It writes ``top_view.png``, ``dcm_cop_time.png``,
``step_durations.png``, ``joint_currents.png`` and ``cycle_timing.png`` into ``out_dir``.
The nominal step timing is the one given, else :func:`nominal_gait` of the recording (its
``strider.gait`` metadata, else the paper's 0.6 s single + 0.15 s double support).
"""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from host import mcap_format as fmt
from host.errors import RecordingError
from host.labels import robot_labels
from host.plot_stats import cycle_timing, joint_currents, step_durations
from host.plot_walk import dcm_cop_in_time, top_view
from host.recording import Recording
from host.steps import NominalGait


def nominal_gait(
    recording: Recording,
    single_support_s: float | None = None,
    double_support_s: float | None = None,
) -> NominalGait:
    """Each duration [s] as given, else from the file's ``strider.gait``, else the paper's."""
    data = recording.metadata.get(fmt.METADATA_GAIT, {})
    try:
        stored = NominalGait.from_metadata(data)
    except ValueError as exc:
        raise RecordingError(f"{recording.path}: bad {fmt.METADATA_GAIT} metadata: {exc}") from None
    return NominalGait(
        stored.single_support_s if single_support_s is None else single_support_s,
        stored.double_support_s if double_support_s is None else double_support_s,
    )


def make_plots(
    recording: Recording, out_dir: str | Path, gait: NominalGait | None = None
) -> list[Path]:
    """Write every figure as PNG into ``out_dir`` (created); the paths written."""
    if len(recording.records) < 2:
        raise RecordingError(
            f"{recording.path}: {len(recording.records)} records; plots need at least 2"
        )
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise RecordingError(f"{out}: cannot create: {exc.strerror}") from None
    schema = recording.schema
    labels = robot_labels(schema.joint_count, schema.chain_count)
    figures: dict[str, Figure] = {
        "top_view": top_view(recording, labels),
        "dcm_cop_time": dcm_cop_in_time(recording),
        "step_durations": step_durations(recording, gait or nominal_gait(recording)),
        "joint_currents": joint_currents(recording, labels),
        "cycle_timing": cycle_timing(recording),
    }
    written = []
    for name, figure in figures.items():
        path = out / f"{name}.png"
        try:
            figure.savefig(path, dpi=110)
        except OSError as exc:
            raise RecordingError(f"{path}: cannot write: {exc.strerror}") from None
        written.append(path)
    return written
